#include "dem/dem_options.hpp"

#include <algorithm>
#include <cmath>

#include "mpi/error.hpp"
#include "mpi/options.hpp"

namespace fedem {

namespace {

PetscErrorCode read_material(PetscOptionItems *PetscOptionsObject, const std::string &prefix, Material &m) {
  PetscFunctionBeginUser;
  const std::string p = "-dem_" + prefix;
  PetscCall(opt_real(PetscOptionsObject, (p + "density").c_str(), "Particle density (kg/m^3)", &m.density));
  PetscCall(opt_real(PetscOptionsObject, (p + "young").c_str(), "Particle contact modulus E of Eq. 5 (Pa)",
                     &m.young));
  PetscCall(opt_real(PetscOptionsObject, (p + "kt_kn").c_str(), "Tangential/normal stiffness ratio KT/KN (-)",
                     &m.kt_kn));
  PetscCall(opt_real(PetscOptionsObject, (p + "friction").c_str(),
                     "Inter-particle friction tan(phi_micro) (-)", &m.friction));
  PetscCall(opt_real(PetscOptionsObject, (p + "rolling_beta").c_str(),
                     "Rolling stiffness coefficient beta_r (-)", &m.rolling_beta));
  PetscCall(opt_real(PetscOptionsObject, (p + "rolling_eta").c_str(),
                     "Rolling moment limit coefficient eta_r (-)", &m.rolling_eta));
  PetscFunctionReturn(0);
}

void check_material(OptionErrors &e, const std::string &p, const Material &m) {
  e.require(m.density > 0, "-dem_" + p + "density must be > 0 (kg/m^3)");
  e.require(m.young > 0, "-dem_" + p + "young must be > 0 (Pa)");
  e.require(m.kt_kn >= 0 && m.kt_kn <= 1, "-dem_" + p + "kt_kn must be in [0, 1]");
  e.require(m.friction >= 0, "-dem_" + p + "friction must be >= 0");
  e.require(m.rolling_beta >= 0, "-dem_" + p + "rolling_beta must be >= 0");
  e.require(m.rolling_eta >= 0, "-dem_" + p + "rolling_eta must be >= 0");
}

PetscErrorCode read_all(MPI_Comm comm, DemOptions &o, long long &nmat, std::vector<double> &box,
                        std::vector<std::string> &wall_names, Material &wall, PetscBool (&wall_set)[2],
                        std::vector<double> &gravity, long long &steps, long long &pmax, long long &out_every,
                        long long &balance_every) {
  PetscFunctionBeginUser;
  PetscOptionsBegin(comm, "", "fedem DEM engine options (docs/model.md section 1)", "");
  PetscCall(
      opt_string(PetscOptionsObject, "-dem_particles_file",
                 "Particle file: 'x y z r' per line, SI units, '#' comments; optional columns (see README)",
                 &o.particles_file));
  PetscCall(opt_int(PetscOptionsObject, "-dem_particles_max",
                    "Read only the first N particles of the file (-1: all)", &pmax));
  PetscCall(opt_int(PetscOptionsObject, "-dem_steps", "Number of DE steps of the run (-)", &steps));
  PetscCall(opt_real(PetscOptionsObject, "-dem_dt",
                     "DE time step (s); 0: P-wave estimate dt_safety*min r*sqrt(rho/E)", &o.params.dt));
  PetscCall(opt_real(PetscOptionsObject, "-dem_dt_safety", "Safety factor of the P-wave time step (-)",
                     &o.params.dt_safety));
  PetscCall(opt_real(PetscOptionsObject, "-dem_damping",
                     "Cundall local damping coefficient lambda (-), in [0, 1)", &o.params.damping));
  PetscCall(opt_reals(PetscOptionsObject, "-dem_gravity", "Gravity vector gx,gy,gz (m/s^2)", &gravity));
  PetscCall(opt_bool(PetscOptionsObject, "-dem_rolling", "Rolling resistance between particles (Eq. 8-10)",
                     &o.params.rolling));
  PetscCall(read_material(PetscOptionsObject, "", o.materials[0]));
  PetscCall(opt_int(
      PetscOptionsObject, "-dem_material_count",
      "Number of particle materials; material k>0 is set by -dem_mat<k>_density etc. (default: material 0)",
      &nmat));
  if (nmat > 1 && nmat <= 64) {
    o.materials.resize(static_cast<std::size_t>(nmat), o.materials[0]);
    for (long long k = 1; k < nmat; ++k)
      PetscCall(read_material(PetscOptionsObject, "mat" + std::to_string(k) + "_", o.materials[k]));
  }
  PetscCall(opt_reals(PetscOptionsObject, "-dem_box", "Domain box xlo,xhi,ylo,yhi,zlo,zhi (m)", &box));
  PetscCall(opt_real(PetscOptionsObject, "-dem_box_margin",
                     "Distance a particle may leave the box by before it is an error (m)",
                     &o.params.domain_margin));
  PetscCall(opt_strings(PetscOptionsObject, "-dem_walls", "Box faces that are walls, from x0,x1,y0,y1,z0,z1",
                        &wall_names));
  PetscCall(opt_real(PetscOptionsObject, "-dem_wall_young",
                     "Wall contact modulus (Pa); default: the particles'", &wall.young, &wall_set[0]));
  PetscCall(opt_real(PetscOptionsObject, "-dem_wall_kt_kn", "Wall KT/KN ratio (-); default: the particles'",
                     &wall.kt_kn, &wall_set[1]));
  PetscCall(opt_real(PetscOptionsObject, "-dem_wall_friction",
                     "Wall friction coefficient (-); 0: polished container", &wall.friction));
  PetscCall(
      opt_real(PetscOptionsObject, "-dem_skin", "Verlet skin (m); 0: 0.2 x mean radius", &o.params.skin));
  PetscCall(opt_int(PetscOptionsObject, "-dem_balance_every",
                    "Neighbour rebuilds between slab load-balance checks (0: never)", &balance_every));
  PetscCall(opt_real(PetscOptionsObject, "-dem_balance_tol",
                     "Rebalance the slabs when max/mean work exceeds this (-)", &o.params.balance_tolerance));
  PetscCall(
      opt_choice(PetscOptionsObject, "-dem_balance_weight",
                 "Work of a particle: count (1 + its pairs: reproducible slabs) or time (that scaled by "
                 "its rank's measured seconds per unit: cores of unequal speed)",
                 {"count", "time"}, &o.balance_weight));
  PetscCall(opt_int(PetscOptionsObject, "-dem_output_every",
                    "DE steps between HDF5/XDMF snapshots (0: the final state only)", &out_every));
  PetscCall(opt_string(PetscOptionsObject, "-dem_export_file",
                       "Write the final particles as text 'id x y z r vx vy vz' (sorted by id)",
                       &o.export_file));
  PetscOptionsEnd();
  PetscFunctionReturn(0);
}

}  // namespace

DemOptions read_dem_options(MPI_Comm comm) {
  DemOptions o;
  long long nmat = 1, steps = o.steps, pmax = o.particles_max, out_every = o.output_every;
  long long balance_every = o.params.balance_every;
  std::vector<double> box{0.0, 1.1, 0.0, 0.3, 0.0, 0.9};
  std::vector<double> gravity{0.0, 0.0, -9.81};
  std::vector<std::string> wall_names{"x0", "x1", "y0", "y1", "z0"};
  Material wall = o.materials[0];
  wall.friction = 0.0;
  o.params.domain_margin = -1;
  PetscBool wall_set[2] = {PETSC_FALSE, PETSC_FALSE};  // -dem_wall_young, -dem_wall_kt_kn given
  FEDEM_PETSC_ALL(read_all(comm, o, nmat, box, wall_names, wall, wall_set, gravity, steps, pmax, out_every,
                           balance_every));
  // Wall stiffness follows the particles' unless it was given (PETSc's flag, not the value: an
  // explicit value equal to the default counts as given).
  if (!wall_set[0]) wall.young = o.materials[0].young;
  if (!wall_set[1]) wall.kt_kn = o.materials[0].kt_kn;
  wall.rolling_beta = 0;

  OptionErrors e;
  e.require(nmat >= 1 && nmat <= 64, "-dem_material_count must be in [1, 64]");
  for (std::size_t k = 0; k < o.materials.size(); ++k)
    check_material(e, k == 0 ? "" : "mat" + std::to_string(k) + "_", o.materials[k]);
  e.require(steps >= 0, "-dem_steps must be >= 0");
  e.require(o.params.dt >= 0 && std::isfinite(o.params.dt),
            "-dem_dt must be >= 0 (s); 0 selects the P-wave estimate");
  e.require(o.params.dt_safety > 0 && o.params.dt_safety <= 1, "-dem_dt_safety must be in (0, 1]");
  e.require(o.params.damping >= 0 && o.params.damping < 1, "-dem_damping must be in [0, 1)");
  e.require(gravity.size() == 3, "-dem_gravity needs 3 components gx,gy,gz");
  e.require(box.size() == 6, "-dem_box needs 6 values xlo,xhi,ylo,yhi,zlo,zhi");
  if (box.size() == 6)
    e.require(box[1] > box[0] && box[3] > box[2] && box[5] > box[4],
              "-dem_box: each upper bound must exceed its lower bound");
  e.require(wall.young > 0, "-dem_wall_young must be > 0 (Pa)");
  e.require(wall.friction >= 0, "-dem_wall_friction must be >= 0");
  e.require(wall.kt_kn >= 0 && wall.kt_kn <= 1, "-dem_wall_kt_kn must be in [0, 1]");
  e.require(o.params.skin >= 0, "-dem_skin must be >= 0 (m)");
  e.require(balance_every >= 0, "-dem_balance_every must be >= 0");
  e.require(o.params.balance_tolerance >= 1, "-dem_balance_tol must be >= 1");
  e.require(out_every >= 0, "-dem_output_every must be >= 0");
  e.require(pmax == -1 || pmax > 0, "-dem_particles_max must be -1 (all) or > 0");
  for (const auto &w : wall_names)
    e.require(w == "x0" || w == "x1" || w == "y0" || w == "y1" || w == "z0" || w == "z1",
              "-dem_walls: unknown face '" + w + "' (use x0,x1,y0,y1,z0,z1)");
  e.throw_if_any();

  o.steps = steps;
  o.particles_max = pmax;
  o.output_every = out_every;
  o.params.balance_every = static_cast<int>(balance_every);
  o.params.balance_by_time = o.balance_weight == "time";
  o.params.gravity = {gravity[0], gravity[1], gravity[2]};
  o.params.domain = Box{{box[0], box[2], box[4]}, {box[1], box[3], box[5]}};
  if (o.params.domain_margin < 0)
    o.params.domain_margin = 0.5 * std::max({box[1] - box[0], box[3] - box[2], box[5] - box[4]});
  o.wall_materials = {wall};
  const Box &b = o.params.domain;
  for (const auto &name : wall_names) {
    Wall w;
    w.name = name;
    const int axis = name[0] - 'x';
    const bool upper = name[1] == '1';
    double pt[3] = {b.lo.x, b.lo.y, b.lo.z}, nv[3] = {0, 0, 0};
    const double hi[3] = {b.hi.x, b.hi.y, b.hi.z};
    if (upper) pt[axis] = hi[axis];
    nv[axis] = upper ? -1.0 : 1.0;
    w.point = {pt[0], pt[1], pt[2]};
    w.normal = {nv[0], nv[1], nv[2]};
    o.walls.push_back(w);
  }
  return o;
}

}  // namespace fedem
