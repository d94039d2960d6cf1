// The options database around the modules' tables (mpi/option_table.hpp reads them): the names
// read, so that a misspelled option can be answered with the closest known one; the renamed
// ones; the checks between options (OptionErrors); options given but not read, refused.
// Every rank reads the same database, so these errors are collective.
#pragma once
#include <petscsys.h>

#include <string>
#include <vector>

namespace fedem {

void register_option(const std::string &name);
// An option that is now called `now`: given, the leftover check says so (rather than naming the
// closest option, which for -fe_substeps would be the wrong -fe_subcycles).
void register_renamed_option(const std::string &old_name, const std::string &now);
// The registered option closest to `name` (edit distance), or "" if none is close.
std::string closest_option(const std::string &name);

class OptionErrors {
 public:
  void require(bool ok, const std::string &message) {
    if (!ok && first_.empty()) first_ = message;
  }
  void throw_if_any() const;  // collective fedem::Error with the first message

 private:
  std::string first_;
};

// An option that a module reads but the running study does not use (-dem_steps in a study whose
// stages decide its length): given, it is a collective error "option NAME WHY".
void reject_option(const char *name, const std::string &why);

// Options under `prefix` ("-pack_") that no module read, because the running study reads only
// some of a module's options: given, the first is a collective error "option NAME WHY" (call
// before check_leftover_options, which would call it unknown).
void reject_unread_options(const char *prefix, const std::string &why);

// After every module has read its options: an option nobody read is a collective error
// naming it (and the closest known option).
// Every rank of `comm` holds the same database, so every rank throws the same error.
void check_leftover_options(MPI_Comm comm);

}  // namespace fedem
