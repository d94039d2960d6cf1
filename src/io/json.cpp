#include "io/json.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "mpi/error.hpp"

namespace fedem {

std::string json_escape(const std::string &s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      o += '\\';
      o += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", c);
      o += b;
    } else {
      o += c;
    }
  }
  return o + "\"";
}

static std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

JsonObject &JsonObject::set(const std::string &k, double v) {
  items_.emplace_back(k, num(v));
  return *this;
}
JsonObject &JsonObject::set(const std::string &k, std::int64_t v) {
  items_.emplace_back(k, std::to_string(v));
  return *this;
}
JsonObject &JsonObject::set(const std::string &k, const std::string &v) {
  items_.emplace_back(k, json_escape(v));
  return *this;
}
JsonObject &JsonObject::set(const std::string &k, bool v) {
  items_.emplace_back(k, v ? "true" : "false");
  return *this;
}
JsonObject &JsonObject::set(const std::string &k, const JsonObject &v) {
  items_.emplace_back(k, "\x01");  // placeholder: nested objects are rendered with indentation
  nested_.push_back(v);
  return *this;
}
JsonObject &JsonObject::set(const std::string &k, const std::vector<double> &v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + num(v[i]);
  items_.emplace_back(k, s + "]");
  return *this;
}

std::string JsonObject::str(int indent) const {
  const std::string pad(indent + 2, ' ');
  std::string o = "{\n";
  std::size_t nested = 0;
  for (std::size_t i = 0; i < items_.size(); ++i) {
    const std::string value =
        items_[i].second == "\x01" ? nested_[nested++].str(indent + 2) : items_[i].second;
    o += pad + json_escape(items_[i].first) + ": " + value + (i + 1 < items_.size() ? ",\n" : "\n");
  }
  return o + std::string(indent, ' ') + "}";
}

void write_file_atomic(const std::string &path, const std::string &text) {
  const std::string tmp = path + ".tmp";
  FILE *fp = std::fopen(tmp.c_str(), "w");
  if (!fp) throw Error("cannot write '" + tmp + "': " + std::strerror(errno));
  const bool ok = std::fwrite(text.data(), 1, text.size(), fp) == text.size() && std::fflush(fp) == 0;
  if (std::fclose(fp) != 0 || !ok) throw Error("writing '" + tmp + "' failed (disk full?)");
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw Error("cannot rename '" + tmp + "' to '" + path + "': " + std::strerror(errno));
}

}  // namespace fedem
