// The contact force network as data ParaView draws: one line cell between the centres of each
// pair of touching particles, with its normal and tangential force (docs/model.md section 4).
//
// Datasets (rows of this rank after the lower ranks', as Hdf5Writer places them):
//   contact_ids    (Nc x 2, int64)  ids of A (the lower) and B
//   contact_fn     (Nc, N)          normal force magnitude (compression positive)
//   contact_ft     (Nc x 3, N)      tangential force on B
//   contact_points (2Nc x 3, m)     xA and xB of each contact: the end points of its line
//   contact_cells  (Nc x 2, int64)  the rows of contact_points that contact c joins (2c, 2c + 1)
// The branch vector xB - xA is the difference of a contact's two points (the snapshots' former
// contact_branch dataset, which they no longer write: it would add 24 bytes per contact to what
// the points hold already).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "dem/measured_contacts.hpp"
#include "io/hdf5_file.hpp"
#include "io/xdmf_text.hpp"

namespace fedem {

// Collective: writes the datasets above; returns the global contact count.
std::int64_t write_contact_datasets(Hdf5Writer &h5, MPI_Comm comm, const std::vector<PairContact> &contacts);

// The XDMF grid of the network in `file` (its contact datasets), `contacts` lines.
std::string contact_network_grid(const std::string &name, const std::string &file, std::int64_t contacts,
                                 const double *time = nullptr);

}  // namespace fedem
