// A small JSON object writer for summary.json (numbers at full precision, strings escaped).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace fedem {

class JsonObject {
 public:
  JsonObject &set(const std::string &key, double v);
  JsonObject &set(const std::string &key, std::int64_t v);
  JsonObject &set(const std::string &key, int v) { return set(key, static_cast<std::int64_t>(v)); }
  JsonObject &set(const std::string &key, const std::string &v);
  JsonObject &set(const std::string &key, const char *v) { return set(key, std::string(v)); }
  JsonObject &set(const std::string &key, bool v);
  JsonObject &set(const std::string &key, const JsonObject &v);
  JsonObject &set(const std::string &key, const std::vector<double> &v);
  std::string str(int indent = 0) const;

 private:
  std::vector<std::pair<std::string, std::string>> items_;  // key -> encoded value, in order
  std::vector<JsonObject> nested_;
};

std::string json_escape(const std::string &s);
// Writes `text` to `path` atomically (temporary file + rename); throws fedem::Error on failure.
void write_file_atomic(const std::string &path, const std::string &text);

}  // namespace fedem
