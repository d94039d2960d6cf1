#include "app/coupled_checkpoint.hpp"

#include <algorithm>
#include <cstring>

#include "mpi/bit_cast.hpp"
#include "mpi/error.hpp"

namespace fedem {

namespace {

void put3(std::vector<double> &row, Vec3 a) {
  row.push_back(a.x);
  row.push_back(a.y);
  row.push_back(a.z);
}

Vec3 get3(const double *p) {
  return {p[0], p[1], p[2]};
}

}  // namespace

CoupledState capture_coupled_state(FeModel &model, const DynamicRelaxation &dr, Coupling &coupling) {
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
  CoupledState out;
  std::vector<double> &rows = out.rows;
  rows.reserve(s.node.size() * kCoupledRowWidth);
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
  out.fe_steps = s.fe_steps;
  out.steps_in_interval = s.steps_in_interval;
  out.held = s.held;
  out.last_interval_force = s.last_interval_force;
  out.mass_scale = model.mass_scale();
  out.dr = dr.state();
  out.nodes = static_cast<std::int64_t>(s.node.size());
  MPI_Allreduce(MPI_IN_PLACE, &out.nodes, 1, MPI_INT64_T, MPI_SUM, model.comm());
  return out;
}

std::string write_coupled_state(CheckpointWriter &w, const CoupledState &s, const std::string &group) {
  // Everything to rank 0, in node id order.
  int rank = 0, size = 1;
  MPI_Comm_rank(w.comm(), &rank);
  MPI_Comm_size(w.comm(), &size);
  int n = static_cast<int>(s.rows.size());
  std::vector<int> counts(size), disp(size);
  MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, w.comm());
  int total = 0;
  for (int k = 0; k < size; ++k) disp[k] = total, total += counts[k];
  std::vector<double> all(rank == 0 ? static_cast<std::size_t>(total) : 0);
  MPI_Gatherv(s.rows.data(), n, MPI_DOUBLE, all.data(), counts.data(), disp.data(), MPI_DOUBLE, 0, w.comm());
  std::vector<double> sorted;
  if (rank == 0) {
    constexpr int kWidth = kCoupledRowWidth;
    const std::size_t nn = all.size() / kWidth;
    std::vector<std::size_t> order(nn);
    for (std::size_t k = 0; k < nn; ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return bits_as_int64(all[a * kWidth]) < bits_as_int64(all[b * kWidth]);
    });
    sorted.reserve(all.size());
    for (std::size_t k : order) sorted.insert(sorted.end(), &all[k * kWidth], &all[k * kWidth] + kWidth);
  }
  w.group(group);
  w.attribute(group, "fe_steps", s.fe_steps);
  w.attribute(group, "steps_in_interval", s.steps_in_interval);
  w.attribute(group, "held", static_cast<std::int64_t>(s.held));
  w.attribute(group, "mass_scale", s.mass_scale);
  w.attribute(group, "nodes", s.nodes);
  w.attribute(group, "dr_steps", s.dr.steps);
  w.attribute(group, "dr_damping", s.dr.damping);
  w.attribute(group, "dr_last_ratio", s.dr.last_ratio);
  w.attribute(group, "dr_have_previous", static_cast<std::int64_t>(s.dr.have_previous));
  w.attribute(group, "dr_averaged", s.dr.averaged);
  const Vec3 &f = s.last_interval_force;
  w.write(group + "/last_interval_force",
          rank == 0 ? std::vector<double>{f.x, f.y, f.z} : std::vector<double>{}, 3);
  w.write(group + "/state", sorted, kCoupledRowWidth);
  return std::to_string(s.nodes) + " FE nodes, step " + std::to_string(s.steps_in_interval) +
         " of an FE interval";
}

std::string write_coupled_checkpoint(CheckpointWriter &w, FeModel &model, const DynamicRelaxation &dr,
                                     Coupling &coupling) {
  return write_coupled_state(w, capture_coupled_state(model, dr, coupling), "coupled");
}

CoupledState read_coupled_state(const CheckpointReader &r, const std::string &group, const FeModel &model) {
  r.check(r.has(group) ? ""
                       : "has no coupled (FE and coupling) section: it was written by a DEM-only run (-study "
                         "dem)");
  CoupledState s;
  s.nodes = r.int_attribute(group, "nodes");
  r.check(s.nodes != model.mesh().global_nodes()
              ? "holds " + std::to_string(s.nodes) + " FE nodes, this run's mesh has " +
                    std::to_string(model.mesh().global_nodes()) + " (a different mesh)"
              : "");
  s.mass_scale = r.real_attribute(group, "mass_scale");
  r.check(s.mass_scale != model.mass_scale()
              ? "was written with FE mass scale " + std::to_string(s.mass_scale) +
                    ", this run's setup gives " + std::to_string(model.mass_scale())
              : "");
  std::vector<double> lif;
  r.read(group + "/state", 0, s.nodes, kCoupledRowWidth, s.rows);
  r.read(group + "/last_interval_force", 0, 1, 3, lif);
  s.last_interval_force = get3(lif.data());
  s.fe_steps = r.int_attribute(group, "fe_steps");
  s.steps_in_interval = r.int_attribute(group, "steps_in_interval");
  s.held = r.int_attribute(group, "held") != 0;
  s.dr.steps = r.int_attribute(group, "dr_steps");
  s.dr.damping = r.real_attribute(group, "dr_damping");
  s.dr.last_ratio = r.real_attribute(group, "dr_last_ratio");
  s.dr.have_previous = r.int_attribute(group, "dr_have_previous") != 0;
  s.dr.averaged = r.int_attribute(group, "dr_averaged");
  return s;
}

namespace {

// The FE state of this rank's owned nodes from the rows; "" or what is missing.
std::string apply_rows(const CoupledState &cs, FeModel &model, DynamicRelaxation &dr, Coupling::State &s) {
  constexpr int kWidth = kCoupledRowWidth;
  const std::size_t nodes = cs.rows.size() / kWidth;
  s.fe_steps = cs.fe_steps;
  s.steps_in_interval = static_cast<int>(cs.steps_in_interval);
  s.held = cs.held;
  s.last_interval_force = cs.last_interval_force;
  std::vector<std::pair<std::int64_t, std::size_t>> row_of;
  row_of.reserve(nodes);
  for (std::size_t k = 0; k < nodes; ++k) {
    const double *p = &cs.rows[k * kWidth];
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
    row_of.push_back({s.node.back(), k});
  }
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
    const double *p = &cs.rows[it->second * kWidth];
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
  return bad;
}

void finish_apply(const CoupledState &cs, FeModel &model, DynamicRelaxation &dr, Coupling &coupling,
                  const Coupling::State &s) {
  dr.restore(cs.dr);
  model.refresh_local();
  coupling.restore(s);
}

}  // namespace

void apply_coupled_state(const CoupledState &cs, FeModel &model, DynamicRelaxation &dr, Coupling &coupling) {
  Coupling::State s;
  const std::string bad = apply_rows(cs, model, dr, s);
  check_collective(model.comm(),
                   bad.empty() ? "" : "the FE state held in memory " + bad + " (internal error)");
  finish_apply(cs, model, dr, coupling, s);
}

void read_coupled_checkpoint(const CheckpointReader &r, FeModel &model, DynamicRelaxation &dr,
                             Coupling &coupling) {
  const CoupledState cs = read_coupled_state(r, "coupled", model);
  Coupling::State s;
  r.check(apply_rows(cs, model, dr, s));
  finish_apply(cs, model, dr, coupling, s);
}

}  // namespace fedem
