#include "dem/dem_options.hpp"

#include <algorithm>
#include <cmath>

#include "mpi/error.hpp"
#include "mpi/option_table.hpp"

namespace fedem {

namespace {

std::vector<OptionRow> material_rows(const std::string &prefix, Material &m) {
  const std::string p = "-dem_" + prefix;
  return {
      {p + "density", "Particle density", "kg/m^3", &m.density, Range::greater_than(0)},
      {p + "young", "Particle contact modulus E of Eq. 5", "Pa", &m.young, Range::greater_than(0)},
      {p + "kt_kn", "Tangential/normal stiffness ratio KT/KN", "-", &m.kt_kn, Range::closed(0, 1)},
      {p + "friction", "Inter-particle friction tan(phi_micro)", "-", &m.friction, Range::at_least(0)},
      {p + "rolling_beta", "Rolling stiffness coefficient beta_r", "-", &m.rolling_beta, Range::at_least(0)},
      {p + "rolling_eta", "Rolling moment limit coefficient eta_r", "-", &m.rolling_eta, Range::at_least(0)},
  };
}

}  // namespace

DemOptions read_dem_options(MPI_Comm comm) {
  DemOptions o;
  int nmat = 1;
  std::vector<double> box{0.0, 1.1, 0.0, 0.3, 0.0, 0.9};
  std::vector<double> gravity{0.0, 0.0, -9.81};
  std::vector<std::string> wall_names{"x0", "x1", "y0", "y1", "z0"};
  Material wall = o.materials[0];
  wall.friction = 0.0;
  o.params.domain_margin = -1;
  bool wall_young_given = false, wall_kt_kn_given = false;
  DemParams &p = o.params;
  std::vector<OptionRow> rows = {
      {"-dem_particles_file",
       "Particle file: 'x y z r' per line, SI units, '#' comments; optional columns (see README)",
       &o.particles_file},
      {"-dem_particles_max", "Read only the first N particles of the file", "", &o.particles_max,
       Range::greater_than(0).or_value(-1, "all")},
      {"-dem_steps", "Number of DE steps of the run", "", &o.steps, Range::at_least(0)},
      {"-dem_dt", "DE time step, 0 for the P-wave estimate dt_safety*min r*sqrt(rho/E)", "s", &p.dt,
       Range::at_least(0)},
      {"-dem_dt_safety", "Safety factor of the P-wave time step", "-", &p.dt_safety,
       Range::open_closed(0, 1)},
      {"-dem_damping", "Cundall local damping coefficient lambda", "-", &p.damping, Range::closed_open(0, 1)},
      {"-dem_gravity", "Gravity vector gx,gy,gz", "m/s^2", &gravity, 3},
      {"-dem_rolling", "Rolling resistance between particles (Eq. 8-10)", &p.rolling},
  };
  for (OptionRow &row : material_rows("", o.materials[0])) rows.push_back(row);
  rows.insert(
      rows.end(),
      {
          {"-dem_material_count",
           "Number of particle materials; material k>0 is set by -dem_mat<k>_density etc. (unset: "
           "material 0's)",
           "", &nmat, Range::closed(1, 64)},
          {"-dem_box", "Domain box xlo,xhi,ylo,yhi,zlo,zhi", "m", &box, 6},
          {"-dem_box_margin",
           "Distance a particle may leave the box by before it is an error, < 0 for half the box's "
           "largest edge",
           "m", &p.domain_margin},
          {"-dem_walls", "Box faces that are walls", &wall_names, {"x0", "x1", "y0", "y1", "z0", "z1"}},
          {"-dem_wall_young", "Wall contact modulus, if not given the particles' -dem_young", "Pa",
           &wall.young, Range::greater_than(0), &wall_young_given},
          {"-dem_wall_kt_kn", "Wall KT/KN ratio, if not given the particles' -dem_kt_kn", "-", &wall.kt_kn,
           Range::closed(0, 1), &wall_kt_kn_given},
          {"-dem_wall_friction", "Wall friction coefficient, 0 for a polished container", "-", &wall.friction,
           Range::at_least(0)},
          {"-dem_skin", "Verlet skin, 0 for 0.2 x mean radius", "m", &p.skin, Range::at_least(0)},
          {"-dem_balance_every", "Neighbour rebuilds between slab load-balance checks (0: never)", "",
           &p.balance_every, Range::at_least(0)},
          {"-dem_balance_tol", "Rebalance the slabs when max/mean work exceeds this", "-",
           &p.balance_tolerance, Range::at_least(1)},
          {"-dem_balance_weight",
           "Work of a particle: count (1 + its pairs: reproducible slabs) or time (that scaled by "
           "its rank's measured seconds per unit: cores of unequal speed)",
           &o.balance_weight,
           {"count", "time"}},
          {"-dem_output_every", "DE steps between HDF5/XDMF snapshots (0: the final state only)", "",
           &o.output_every, Range::at_least(0)},
          {"-dem_export_file", "Write the final particles as text 'id x y z r vx vy vz' (sorted by id)",
           &o.export_file},
      });
  read_options(comm, "fedem DEM engine options (docs/model.md section 1)", rows);
  if (nmat > 1) {
    o.materials.resize(static_cast<std::size_t>(nmat), o.materials[0]);
    std::vector<OptionRow> more;
    for (int k = 1; k < nmat; ++k)
      for (OptionRow &row : material_rows("mat" + std::to_string(k) + "_", o.materials[k]))
        more.push_back(row);
    read_options(comm, "fedem DEM materials k > 0 (-dem_mat<k>_*; unset: material 0's)", more);
  }
  // Wall stiffness follows the particles' unless it was given (PETSc's flag, not the value: an
  // explicit value equal to the default counts as given).
  if (!wall_young_given) wall.young = o.materials[0].young;
  if (!wall_kt_kn_given) wall.kt_kn = o.materials[0].kt_kn;
  wall.rolling_beta = 0;

  OptionErrors e;
  e.require(box[1] > box[0] && box[3] > box[2] && box[5] > box[4],
            "-dem_box: each upper bound must exceed its lower bound");
  e.throw_if_any();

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
