#include "studies/common/pack_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "app/checkpoint_options.hpp"
#include "app/dem_checkpoint.hpp"
#include "app/study_run.hpp"
#include "app/summary.hpp"
#include "dem/box_porosity.hpp"
#include "dem/fabric.hpp"
#include "dem/measured_contacts.hpp"
#include "io/checkpoint.hpp"
#include "mpi/error.hpp"
#include "mpi/reduce.hpp"
#include "studies/common/packing.hpp"

namespace fedem {

bool pack_file_exists(MPI_Comm comm, const std::string &path) {
  int rank = 0, exists = 0;
  MPI_Comm_rank(comm, &rank);
  if (rank == 0) exists = std::filesystem::exists(path) ? 1 : 0;
  MPI_Bcast(&exists, 1, MPI_INT, 0, comm);
  return exists != 0;
}

namespace {

// Collective: each trim's record, with what became of the particles added after it: how many have
// their centre below the level, and how many lie wholly under the cut (under a sheet's bottom
// face: through the grid, or into a pocket of the surface under an aperture), and the lowest
// centre among them (m; the level if there are none).
JsonObject trim_report(const DemSystem &dem, const Packing &packing) {
  const ParticleStore &p = dem.particles();
  JsonObject all;
  for (std::size_t k = 0; k < packing.trims().size(); ++k) {
    const TrimRecord &t = packing.trims()[k];
    std::int64_t later = 0, below_level = 0, under_cut = 0;
    double lowest = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < p.n_owned; ++i) {
      if (p.gid[i] <= t.last_id) continue;
      ++later;
      lowest = std::min(lowest, p.x[i].z);
      below_level += p.x[i].z < t.level;
      under_cut += p.x[i].z + p.r[i] < t.cut;
    }
    JsonObject r;
    r.set("level", t.level);
    r.set("cut", t.cut);
    r.set("sheet", t.sheet);
    r.set("before", t.before);
    r.set("above_cut", t.above_cut);
    r.set("removed", t.removed);
    r.set("after", t.after);
    r.set("last_id", t.last_id);
    r.set("later", global_sum(dem.comm(), later));
    r.set("later_below_level", global_sum(dem.comm(), below_level));
    r.set("later_under_cut", global_sum(dem.comm(), under_cut));
    lowest = -global_max(dem.comm(), -lowest);
    r.set("later_lowest_centre", std::isfinite(lowest) ? lowest : t.level);
    all.set(std::to_string(k), r);
  }
  return all;
}

}  // namespace

PackFileInfo finish_packing(StudyRun &run, Packing &packing, const std::string &path, RunSummary &summary) {
  DemSystem &dem = run.dem();
  MPI_Comm comm = run.comm();
  const PackOptions &o = packing.options();
  packing.use_run_step();  // the file carries the run's step, not a softer packing's
  PackFileInfo info;
  info.base_z = packing.base();
  info.top_z = o.top_z;
  info.seed = o.seed;
  for (const PackStep &s : packing.plan())
    if (s.kind == PackStep::trim && s.sheet >= 0) info.sheet_levels.push_back(s.top);
  // Porosity of the sample: one box over the cloud region, from the base to the top; and of its
  // interior, one largest diameter away from the walls, the base and the top (the wall effect).
  double x0, x1, y0, y1;
  packing.cloud_region(x0, x1, y0, y1);
  const Box whole{{x0, y0, info.base_z}, {x1, y1, info.top_z}};
  const double e = o.sizes.max_diameter();
  const Box interior{whole.lo + Vec3{e, e, e}, whole.hi - Vec3{e, e, e}};
  const ParticleStore &p = dem.particles();
  auto porosity_of = [&](const Box &region) {
    BoxGrid grid;
    const std::string bad = make_box_grid(region, region.hi - region.lo, grid);
    if (!bad.empty()) throw Error("packing: the sample's region: " + bad, true);
    return box_porosity(comm, grid, p.x.data(), p.r.data(), p.n_owned).at(0).porosity;
  };
  info.porosity = porosity_of(whole);
  const bool has_interior =
      interior.hi.x > interior.lo.x && interior.hi.y > interior.lo.y && interior.hi.z > interior.lo.z;
  info.porosity_interior = has_interior ? porosity_of(interior) : info.porosity;
  const DemCounts c = dem.counts();
  info.particles = c.particles;
  info.coordination_number = c.particles > 0 ? 2.0 * static_cast<double>(c.contacts) / c.particles : 0.0;
  const ContactSet contacts = measured_contacts(dem);
  const Fabric f = reduce_fabric(comm, fabric_sums(contacts.pairs, has_interior ? interior : whole, 18));
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) info.fabric[3 * i + j] = f.phi[i][j];
    info.fabric_eigenvalues[i] = f.eigenvalues[i];
  }

  std::string bad_dir;
  if (run.rank() == 0) {
    const std::filesystem::path parent = std::filesystem::path(path).parent_path();
    std::error_code ec;
    if (!parent.empty()) std::filesystem::create_directories(parent, ec);
    if (ec)
      bad_dir =
          "cannot create the directory of packing file '" + path + "': " + ec.message() + " (-pack_file)";
  }
  check_collective(comm, bad_dir);
  {
    CheckpointWriter w(comm, path, dem.step_count(), dem.time());
    w.write_text("options", options_text());
    write_dem_checkpoint(w, dem);
    w.group("pack");
    w.attribute("pack", "base_z", info.base_z);
    w.attribute("pack", "top_z", info.top_z);
    w.attribute("pack", "porosity", info.porosity);
    w.attribute("pack", "porosity_interior", info.porosity_interior);
    w.attribute("pack", "coordination_number", info.coordination_number);
    w.attribute("pack", "particles", info.particles);
    w.attribute("pack", "sheets", static_cast<std::int64_t>(info.sheet_levels.size()));
    w.attribute("pack", "seed", info.seed);
    const bool root = run.rank() == 0;
    w.write("pack/sheet_levels", root ? info.sheet_levels : std::vector<double>());
    w.write("pack/fabric",
            root ? std::vector<double>(info.fabric.begin(), info.fabric.end()) : std::vector<double>(), 3);
    w.write("pack/fabric_eigenvalues",
            root ? std::vector<double>(info.fabric_eigenvalues.begin(), info.fabric_eigenvalues.end())
                 : std::vector<double>());
    w.commit();
  }
  if (run.rank() == 0) {
    std::printf(
        "[pack] %lld particles, porosity %.4f (interior %.4f, target %.3f), coordination number %.3f\n",
        static_cast<long long>(info.particles), info.porosity, info.porosity_interior, o.porosity,
        info.coordination_number);
    std::printf("[pack] fabric diagonal %.4f %.4f %.4f, eigenvalues %.4f %.4f %.4f; saved to %s\n",
                f.phi[0][0], f.phi[1][1], f.phi[2][2], f.eigenvalues[0], f.eigenvalues[1], f.eigenvalues[2],
                path.c_str());
    std::fflush(stdout);
  }
  summary.set("porosity", info.porosity);
  summary.set("porosity_interior", info.porosity_interior);
  summary.set("coordination_number", info.coordination_number);
  summary.set("pack_particles", info.particles);
  summary.set("pack_base_z", info.base_z);
  summary.set("pack_top_z", info.top_z);
  summary.set("fabric", std::vector<double>(info.fabric.begin(), info.fabric.end()));
  summary.set("fabric_eigenvalues",
              std::vector<double>(info.fabric_eigenvalues.begin(), info.fabric_eigenvalues.end()));
  summary.set("pack_sheet_levels", info.sheet_levels);
  summary.set("pack_trims", trim_report(dem, packing));
  summary.set("pack_facet_contacts",
              packing.fe() != nullptr ? packing.fe()->coupling().contact_count() : std::int64_t{0});
  // The grains resting on a sheet touch its ribs by their contact overlap only.
  const double rib_overlap = packing.deepest_rib_overlap();
  summary.set("pack_rib_overlap", rib_overlap);
  summary.set("pack_sheet_placement", o.sheet_placement);
  if (run.rank() == 0 && !info.sheet_levels.empty()) {
    std::printf("[pack] sheets placed by %s; the deepest grain overlap into a rib is %.3g of its radius\n",
                o.sheet_placement.c_str(), rib_overlap);
    std::fflush(stdout);
  }
  return info;
}

PackFileInfo read_pack_file(MPI_Comm comm, const std::string &path, DemSystem &dem) {
  const CheckpointReader r(comm, path);
  r.check(r.has("pack") ? "" : "is not a packing (no 'pack' group): make one with -study pack");
  PackFileInfo info;
  info.base_z = r.real_attribute("pack", "base_z");
  info.top_z = r.real_attribute("pack", "top_z");
  info.porosity = r.real_attribute("pack", "porosity");
  info.porosity_interior = r.real_attribute("pack", "porosity_interior");
  info.coordination_number = r.real_attribute("pack", "coordination_number");
  info.particles = r.int_attribute("pack", "particles");
  info.seed = r.int_attribute("pack", "seed");
  r.read("pack/sheet_levels", 0, r.rows("pack/sheet_levels", 1), 1, info.sheet_levels);
  std::vector<double> v;
  r.read("pack/fabric", 0, 3, 3, v);
  std::copy(v.begin(), v.end(), info.fabric.begin());
  r.read("pack/fabric_eigenvalues", 0, 3, 1, v);
  std::copy(v.begin(), v.end(), info.fabric_eigenvalues.begin());
  DemState s = read_dem_state(r);
  s.step = 0;
  s.time = 0;
  s.bodies.clear();  // the loading run's bodies stay as it defined them
  try {
    dem.restore_state(s);
  } catch (const Error &e) {
    // Its particles do not fit this run (a packing of another box or study): say which file.
    throw Error("packing file '" + path + "' does not fit this run: " + e.what() +
                    " (give -pack_file a packing made with this run's box)",
                e.collective());
  }
  return info;
}

}  // namespace fedem
