#include "app/coupled_checkpoint.hpp"

#include <algorithm>
#include <cstring>

#include "mpi/bit_cast.hpp"
#include "mpi/error.hpp"

namespace fedem {

namespace {

// Per FE node: id, u (3), v (3), the coupling's start, velocity, distributed force (9), its exact
// sums (6), the relaxation's previous internal force (3), its averaged load and internal force (6).
constexpr int kWidth = 31;

void put3(std::vector<double> &row, Vec3 a) {
  row.push_back(a.x);
  row.push_back(a.y);
  row.push_back(a.z);
}

Vec3 get3(const double *p) {
  return {p[0], p[1], p[2]};
}

}  // namespace

std::string write_coupled_checkpoint(CheckpointWriter &w, FeModel &model, const DynamicRelaxation &dr,
                                     Coupling &coupling) {
  const Coupling::State s = coupling.state();
  const FeMesh &mesh = model.mesh();
  // FE displacement and velocity of the owned nodes, by the state's node order.
  std::vector<std::pair<std::int64_t, PetscInt>> dof_of;
  for (PetscInt v = 0; v < mesh.num_nodes(); ++v)
    if (mesh.owned(v)) dof_of.push_back({mesh.node_id(v), mesh.owned_dof(v)});
  std::sort(dof_of.begin(), dof_of.end());
  // The coupling's roots are exactly the owned nodes, so both lists match entry by entry.
  bool same = dof_of.size() == s.node.size();
  for (std::size_t k = 0; same && k < s.node.size(); ++k) same = dof_of[k].first == s.node[k];
  if (!same)
    throw Error("coupled checkpoint: the coupling's nodes are not the FE owned nodes (internal error)");
  const PetscScalar *u, *vel, *fp, *pa, *fa;
  FEDEM_PETSC(VecGetArrayRead(model.displacement(), &u));
  FEDEM_PETSC(VecGetArrayRead(model.velocity(), &vel));
  FEDEM_PETSC(VecGetArrayRead(dr.previous_force(), &fp));
  FEDEM_PETSC(VecGetArrayRead(dr.average_load(), &pa));
  FEDEM_PETSC(VecGetArrayRead(dr.average_internal_force(), &fa));
  std::vector<double> rows;
  rows.reserve(s.node.size() * kWidth);
  for (std::size_t k = 0; k < s.node.size(); ++k) {
    const PetscInt d = dof_of[k].second;
    rows.push_back(bits_as_double(s.node[k]));
    for (int c = 0; c < 3; ++c) rows.push_back(PetscRealPart(u[d + c]));
    for (int c = 0; c < 3; ++c) rows.push_back(PetscRealPart(vel[d + c]));
    put3(rows, s.start[k]);
    put3(rows, s.velocity[k]);
    put3(rows, s.distributed[k]);
    for (int c = 0; c < 3; ++c) {
      rows.push_back(bits_as_double(s.sums[3 * k + c].hi));
      rows.push_back(bits_as_double(s.sums[3 * k + c].lo));
    }
    for (int c = 0; c < 3; ++c) rows.push_back(PetscRealPart(fp[d + c]));
    for (int c = 0; c < 3; ++c) rows.push_back(PetscRealPart(pa[d + c]));
    for (int c = 0; c < 3; ++c) rows.push_back(PetscRealPart(fa[d + c]));
  }
  FEDEM_PETSC(VecRestoreArrayRead(model.displacement(), &u));
  FEDEM_PETSC(VecRestoreArrayRead(model.velocity(), &vel));
  FEDEM_PETSC(VecRestoreArrayRead(dr.previous_force(), &fp));
  FEDEM_PETSC(VecRestoreArrayRead(dr.average_load(), &pa));
  FEDEM_PETSC(VecRestoreArrayRead(dr.average_internal_force(), &fa));
  // Everything to rank 0, in node id order.
  int rank = 0, size = 1;
  MPI_Comm_rank(w.comm(), &rank);
  MPI_Comm_size(w.comm(), &size);
  int n = static_cast<int>(rows.size());
  std::vector<int> counts(size), disp(size);
  MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, w.comm());
  int total = 0;
  for (int k = 0; k < size; ++k) disp[k] = total, total += counts[k];
  std::vector<double> all(rank == 0 ? static_cast<std::size_t>(total) : 0);
  MPI_Gatherv(rows.data(), n, MPI_DOUBLE, all.data(), counts.data(), disp.data(), MPI_DOUBLE, 0, w.comm());
  std::vector<double> sorted;
  if (rank == 0) {
    const std::size_t nn = all.size() / kWidth;
    std::vector<std::size_t> order(nn);
    for (std::size_t k = 0; k < nn; ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return bits_as_int64(all[a * kWidth]) < bits_as_int64(all[b * kWidth]);
    });
    sorted.reserve(all.size());
    for (std::size_t k : order) sorted.insert(sorted.end(), &all[k * kWidth], &all[k * kWidth] + kWidth);
  }
  std::int64_t nodes = static_cast<std::int64_t>(s.node.size());
  MPI_Allreduce(MPI_IN_PLACE, &nodes, 1, MPI_INT64_T, MPI_SUM, w.comm());
  w.group("coupled");
  w.attribute("coupled", "fe_steps", s.fe_steps);
  w.attribute("coupled", "steps_in_interval", static_cast<std::int64_t>(s.steps_in_interval));
  w.attribute("coupled", "held", static_cast<std::int64_t>(s.held));
  w.attribute("coupled", "mass_scale", model.mass_scale());
  w.attribute("coupled", "nodes", nodes);
  const DynamicRelaxation::State ds = dr.state();
  w.attribute("coupled", "dr_steps", ds.steps);
  w.attribute("coupled", "dr_damping", ds.damping);
  w.attribute("coupled", "dr_last_ratio", ds.last_ratio);
  w.attribute("coupled", "dr_have_previous", static_cast<std::int64_t>(ds.have_previous));
  w.attribute("coupled", "dr_averaged", ds.averaged);
  w.write("coupled/last_interval_force",
          rank == 0
              ? std::vector<double>{s.last_interval_force.x, s.last_interval_force.y, s.last_interval_force.z}
              : std::vector<double>{},
          3);
  w.write("coupled/state", sorted, kWidth);
  return std::to_string(nodes) + " FE nodes, step " + std::to_string(s.steps_in_interval) +
         " of an FE interval";
}

void read_coupled_checkpoint(const CheckpointReader &r, FeModel &model, DynamicRelaxation &dr,
                             Coupling &coupling) {
  r.check(r.has("coupled")
              ? ""
              : "has no coupled (FE and coupling) section: it was written by a DEM-only run (-study "
                "dem)");
  const std::int64_t nodes = r.int_attribute("coupled", "nodes");
  r.check(nodes != model.mesh().global_nodes()
              ? "holds " + std::to_string(nodes) + " FE nodes, this run's mesh has " +
                    std::to_string(model.mesh().global_nodes()) + " (a different mesh)"
              : "");
  const double scale = r.real_attribute("coupled", "mass_scale");
  r.check(scale != model.mass_scale() ? "was written with FE mass scale " + std::to_string(scale) +
                                            ", this run's setup gives " + std::to_string(model.mass_scale())
                                      : "");
  std::vector<double> rows, lif;
  r.read("coupled/state", 0, nodes, kWidth, rows);
  r.read("coupled/last_interval_force", 0, 1, 3, lif);
  Coupling::State s;
  s.fe_steps = r.int_attribute("coupled", "fe_steps");
  s.steps_in_interval = static_cast<int>(r.int_attribute("coupled", "steps_in_interval"));
  s.held = r.int_attribute("coupled", "held") != 0;
  s.last_interval_force = get3(lif.data());
  std::vector<std::pair<std::int64_t, std::size_t>> row_of;
  for (std::int64_t k = 0; k < nodes; ++k) {
    const double *p = &rows[static_cast<std::size_t>(k) * kWidth];
    s.node.push_back(bits_as_int64(p[0]));
    s.start.push_back(get3(p + 7));
    s.velocity.push_back(get3(p + 10));
    s.distributed.push_back(get3(p + 13));
    for (int c = 0; c < 3; ++c) {
      ExactSum e;
      e.hi = bits_as_int64(p[16 + 2 * c]);
      e.lo = bits_as_int64(p[17 + 2 * c]);
      s.sums.push_back(e);
    }
    row_of.push_back({s.node.back(), static_cast<std::size_t>(k)});
  }
  // The FE state of this rank's owned nodes.
  const FeMesh &mesh = model.mesh();
  std::string bad;
  PetscScalar *u, *vel, *fp, *pa, *fa;
  FEDEM_PETSC(VecGetArray(model.displacement(), &u));
  FEDEM_PETSC(VecGetArray(model.velocity(), &vel));
  FEDEM_PETSC(VecGetArray(dr.previous_force(), &fp));
  FEDEM_PETSC(VecGetArray(dr.average_load(), &pa));
  FEDEM_PETSC(VecGetArray(dr.average_internal_force(), &fa));
  for (PetscInt v = 0; v < mesh.num_nodes() && bad.empty(); ++v) {
    if (!mesh.owned(v)) continue;
    const auto it =
        std::lower_bound(row_of.begin(), row_of.end(), std::make_pair(mesh.node_id(v), std::size_t{0}));
    if (it == row_of.end() || it->first != mesh.node_id(v)) {
      bad = "has no state for FE node " + std::to_string(mesh.node_id(v));
      break;
    }
    const double *p = &rows[it->second * kWidth];
    const PetscInt d = mesh.owned_dof(v);
    for (int c = 0; c < 3; ++c) {
      u[d + c] = p[1 + c], vel[d + c] = p[4 + c], fp[d + c] = p[22 + c];
      pa[d + c] = p[25 + c], fa[d + c] = p[28 + c];
    }
  }
  FEDEM_PETSC(VecRestoreArray(model.displacement(), &u));
  FEDEM_PETSC(VecRestoreArray(model.velocity(), &vel));
  FEDEM_PETSC(VecRestoreArray(dr.previous_force(), &fp));
  FEDEM_PETSC(VecRestoreArray(dr.average_load(), &pa));
  FEDEM_PETSC(VecRestoreArray(dr.average_internal_force(), &fa));
  r.check(bad);
  DynamicRelaxation::State ds;
  ds.steps = r.int_attribute("coupled", "dr_steps");
  ds.damping = r.real_attribute("coupled", "dr_damping");
  ds.last_ratio = r.real_attribute("coupled", "dr_last_ratio");
  ds.have_previous = r.int_attribute("coupled", "dr_have_previous") != 0;
  ds.averaged = r.int_attribute("coupled", "dr_averaged");
  dr.restore(ds);
  model.refresh_local();
  coupling.restore(s);
}

}  // namespace fedem
