#include "app/measurements.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "dem/box_stress.hpp"
#include "dem/contact_network.hpp"
#include "dem/fabric.hpp"
#include "dem/measured_contacts.hpp"
#include "dem/particle_displacement.hpp"
#include "io/json.hpp"
#include "mpi/error.hpp"
#include "mpi/option_table.hpp"

namespace fedem {

namespace {

bool wants(const std::vector<std::string> &labels, const std::string &label) {
  return std::find(labels.begin(), labels.end(), label) != labels.end() ||
         std::find(labels.begin(), labels.end(), "all") != labels.end();
}

bool distinct(std::vector<std::string> v) {
  std::sort(v.begin(), v.end());
  return std::adjacent_find(v.begin(), v.end()) == v.end();
}

Box box_of(const std::vector<double> &v, const Box &fallback) {
  return v.empty() ? fallback : Box{{v[0], v[2], v[4]}, {v[1], v[3], v[5]}};
}

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

std::string region_text(const Box &b) {
  char s[256];
  std::snprintf(s, sizeof s, "[%.9g, %.9g) x [%.9g, %.9g) x [%.9g, %.9g) m", b.lo.x, b.hi.x, b.lo.y, b.hi.y,
                b.lo.z, b.hi.z);
  return s;
}

std::string grid_text(const BoxGrid &g) {
  char s[256];
  std::snprintf(s, sizeof s, "%d x %d x %d boxes of %.9g x %.9g x %.9g m from (%.9g, %.9g, %.9g) m", g.n[0],
                g.n[1], g.n[2], g.size.x, g.size.y, g.size.z, g.lo.x, g.lo.y, g.lo.z);
  return s;
}

// i,j,k and the centre of a box: the first columns of the grid files.
std::string box_columns(const BoxGrid &g, std::size_t b) {
  int i, j, k;
  g.cell(b, i, j, k);
  const Vec3 c = g.centre(b);
  return std::to_string(i) + "," + std::to_string(j) + "," + std::to_string(k) + "," + num(c.x) + "," +
         num(c.y) + "," + num(c.z);
}
const char *const kBoxHeader = "i,j,k,x (m),y (m),z (m)";

std::string stress_columns(const BoxStress &s) {
  std::string t = std::to_string(s.contacts);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) t += "," + num(s.sigma[i][j]);
  return t;
}
const char *const kStressHeader =
    "contacts (-),s_xx (Pa),s_xy (Pa),s_xz (Pa),s_yx (Pa),s_yy (Pa),s_yz (Pa),s_zx (Pa),s_zy (Pa),s_zz (Pa)";

std::vector<double> xyz(const std::vector<Vec3> &v) {
  std::vector<double> out(3 * v.size());
  for (std::size_t k = 0; k < v.size(); ++k)
    out[3 * k] = v[k].x, out[3 * k + 1] = v[k].y, out[3 * k + 2] = v[k].z;
  return out;
}

// Seconds of a measurement, added to `total` at the end of the scope. It starts after a barrier, so
// that a rank's wait for the others' previous work is not counted as this measurement's.
class Stopwatch {
 public:
  Stopwatch(MPI_Comm comm, double &total) : total_(total), t0_((MPI_Barrier(comm), MPI_Wtime())) {}
  ~Stopwatch() { total_ += MPI_Wtime() - t0_; }

 private:
  double &total_;
  double t0_;
};

}  // namespace

std::string stage_file_name(const std::string &label) {
  std::string s = label;
  for (char &c : s)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
          c == '_' || c == '-'))
      c = '_';
  return s.empty() ? "_" : s;
}

MeasureOptions Measurements::read(MPI_Comm comm) {
  MeasureOptions o;
  const std::string at = " (comma-separated stage labels, 'all': every stage)";
  read_options(
      comm, "fedem measurements at the end of stages (docs/model.md section 4)",
      {
          {"-measure_fabric_at",
           "Stages at whose end the fabric tensor (Eq. 13) and contact-orientation roses are written" + at,
           &o.fabric_at},
          {"-measure_fabric_region",
           "Fabric region xlo,xhi,ylo,yhi,zlo,zhi: contacts whose contact point lies inside (default: "
           "the DEM box)",
           "m", &o.fabric_region, 6},
          {"-measure_rose_bins", "Bins of each contact-orientation histogram over 0-180 deg", "",
           &o.rose_bins, Range::closed(1, 3600)},
          {"-measure_stress_at",
           "Stages at whose end the Love-Weber stress (Eq. 14) of the box grid is written" + at,
           &o.stress_at},
          {"-measure_stress_region",
           "Region xlo,xhi,ylo,yhi,zlo,zhi tiled by the stress boxes (default: the DEM box)", "m",
           &o.stress_region, 6},
          {"-measure_stress_box", "Stress box edges bx,by,bz", "m", &o.stress_box, 3},
          {"-measure_stress_profile",
           "Vertical line x,y: also write the stress of the column of stress boxes centred on it, over the "
           "stress region's height",
           "m", &o.stress_profile, 2},
          {"-measure_porosity_at", "Stages at whose end the exact porosity of the box grid is written" + at,
           &o.porosity_at},
          {"-measure_porosity_region",
           "Region xlo,xhi,ylo,yhi,zlo,zhi tiled by the porosity boxes (default: the DEM box)", "m",
           &o.porosity_region, 6},
          {"-measure_porosity_box", "Porosity box edges bx,by,bz", "m", &o.porosity_box, 3},
          {"-measure_porosity_change",
           "Stages A,B: the porosity change of every box from the end of A to the end of B",
           &o.porosity_change},
          {"-measure_displacement",
           "Stages A,B[,C...]: the displacement of every particle from the end of A (its reference positions "
           "are reset there) to the end of B, C, ...",
           &o.displacement},
          {"-measure_network_at",
           "Stages at whose end the contact force network (XDMF lines, N) is written" + at, &o.network_at},
      });
  OptionErrors e;
  for (const auto &[name, v] :
       {std::pair<const char *, const std::vector<double> *>{"-measure_fabric_region", &o.fabric_region},
        {"-measure_stress_region", &o.stress_region},
        {"-measure_porosity_region", &o.porosity_region}})
    if (v->size() == 6)
      e.require((*v)[1] > (*v)[0] && (*v)[3] > (*v)[2] && (*v)[5] > (*v)[4],
                std::string(name) + ": each upper bound must exceed its lower bound");
  e.require(o.porosity_change.empty() || (o.porosity_change.size() == 2 && distinct(o.porosity_change)),
            "-measure_porosity_change needs two different stage labels A,B");
  e.require(
      o.displacement.empty() || (o.displacement.size() >= 2 && distinct(o.displacement)),
      "-measure_displacement needs a reference stage and at least one later stage A,B[,C...], all different");
  for (const auto &v : {o.porosity_change, o.displacement})
    e.require(std::find(v.begin(), v.end(), "all") == v.end(),
              "-measure_porosity_change and -measure_displacement name stages, not 'all'");
  e.throw_if_any();
  return o;
}

Measurements::Measurements(MPI_Comm comm, Options o, std::string out_dir, const Box &domain)
    : comm_(comm), o_(std::move(o)), dir_(std::move(out_dir)) {
  MPI_Comm_rank(comm_, &rank_);
  fabric_region_ = box_of(o_.fabric_region, domain);
  stress_region_ = box_of(o_.stress_region, domain);
  porosity_region_ = box_of(o_.porosity_region, domain);
  const Vec3 sb{o_.stress_box[0], o_.stress_box[1], o_.stress_box[2]};
  const Vec3 pb{o_.porosity_box[0], o_.porosity_box[1], o_.porosity_box[2]};
  const char *stress_where = o_.stress_region.empty() ? "the DEM box (-dem_box)" : "-measure_stress_region";
  const char *porosity_where =
      o_.porosity_region.empty() ? "the DEM box (-dem_box)" : "-measure_porosity_region";
  // Only the grids of requested measurements must tile their regions (the defaults need not fit
  // every domain).
  OptionErrors e;
  std::string why;
  if (!o_.stress_at.empty()) {
    why = make_box_grid(stress_region_, sb, stress_grid_);
    e.require(why.empty(),
              "-measure_stress_box: " + why + " of " + stress_where + "; give a box that tiles it");
  }
  if (!o_.porosity_at.empty() || !o_.porosity_change.empty()) {
    why = make_box_grid(porosity_region_, pb, porosity_grid_);
    e.require(why.empty(),
              "-measure_porosity_box: " + why + " of " + porosity_where + "; give a box that tiles it");
  }
  profile_ = !o_.stress_profile.empty() && !o_.stress_at.empty();
  if (profile_) {
    const double x = o_.stress_profile[0], y = o_.stress_profile[1];
    const Box column{{x - 0.5 * sb.x, y - 0.5 * sb.y, stress_region_.lo.z},
                     {x + 0.5 * sb.x, y + 0.5 * sb.y, stress_region_.hi.z}};
    why = make_box_grid(column, sb, profile_grid_);
    e.require(why.empty(), "-measure_stress_profile: " + why + " of the column under the line");
  }
  e.throw_if_any();
}

bool Measurements::any() const {
  return !o_.fabric_at.empty() || !o_.stress_at.empty() || !o_.porosity_at.empty() ||
         !o_.network_at.empty() || !o_.porosity_change.empty() || !o_.displacement.empty();
}

void Measurements::write_text(const std::string &name, const std::string &text) const {
  std::string err;
  if (rank_ == 0) {
    try {
      write_file_atomic(path(name), text);
    } catch (const std::exception &x) {
      err = x.what();
    }
  }
  check_collective(comm_, err);
}

void Measurements::summarize(RunSummary &summary) const {
  for (const auto &[name, s] : seconds_) summary.phase("measure_" + name, s);
}

std::vector<BoxPorosity> Measurements::porosity_of(const std::string &label, DemSystem &dem, bool write) {
  const ParticleStore &ps = dem.particles();
  std::vector<BoxPorosity> p;
  {
    Stopwatch w(comm_, seconds_["porosity"]);
    p = box_porosity(comm_, porosity_grid_, ps.x.data(), ps.r.data(), ps.n_owned);
  }
  porosity_[label] = p;
  if (!write) return p;
  std::string t =
      "# exact porosity 1 - V_solid/V_box (sphere-box intersection volumes) at the end of stage '" + label +
      "'\n# " + grid_text(porosity_grid_) + "\n" + kBoxHeader +
      ",particles (-),solid_volume (m^3),porosity (-)\n";
  for (std::size_t b = 0; b < p.size(); ++b)
    t += box_columns(porosity_grid_, b) + "," + std::to_string(p[b].particles) + "," +
         num(p[b].solid_volume) + "," + num(p[b].porosity) + "\n";
  write_text("porosity_" + stage_file_name(label) + ".csv", t);
  return p;
}

// The porosity of an earlier stage: kept since it ended, or read back from its file (a run resumed
// after it). %.17g gives the same doubles back.
std::vector<BoxPorosity> Measurements::earlier_porosity(const std::string &label) {
  const auto it = porosity_.find(label);
  if (it != porosity_.end()) return it->second;
  const std::string file = path("porosity_" + stage_file_name(label) + ".csv");
  std::vector<double> values(porosity_grid_.count());
  int ok = 0;
  if (rank_ == 0) {
    std::ifstream in(file);
    std::string line;
    std::size_t n = 0;
    while (in && std::getline(in, line)) {
      if (line.empty() || line[0] == '#' || line[0] == 'i') continue;
      const std::size_t comma = line.rfind(',');
      if (n < values.size()) values[n] = std::stod(line.substr(comma + 1));
      ++n;
    }
    ok = n == values.size();
  }
  MPI_Bcast(&ok, 1, MPI_INT, 0, comm_);
  if (!ok)
    throw Error("-measure_porosity_change: no porosity of stage '" + label +
                    "' (it has not ended in this run, and " + file + " is missing or has another grid)",
                true);
  MPI_Bcast(values.data(), static_cast<int>(values.size()), MPI_DOUBLE, 0, comm_);
  std::vector<BoxPorosity> p(values.size());
  for (std::size_t b = 0; b < p.size(); ++b) p[b].porosity = values[b];
  return p;
}

void Measurements::at_stage_end(const std::string &label, DemSystem &dem) {
  const bool fabric = wants(o_.fabric_at, label), stress = wants(o_.stress_at, label);
  const bool network = wants(o_.network_at, label);
  const bool change_from = !o_.porosity_change.empty() && o_.porosity_change[0] == label;
  const bool change_to = !o_.porosity_change.empty() && o_.porosity_change[1] == label;
  const bool porosity = wants(o_.porosity_at, label) || change_from || change_to;
  const bool displacement_ref = !o_.displacement.empty() && o_.displacement[0] == label;
  const bool displacement_out = std::find(o_.displacement.begin() + (o_.displacement.empty() ? 0 : 1),
                                          o_.displacement.end(), label) != o_.displacement.end();
  if (!fabric && !stress && !network && !porosity && !displacement_ref && !displacement_out) return;
  const std::string stage = stage_file_name(label);
  const double t_start = MPI_Wtime();
  std::string done;  // what was written, for the log line

  ContactSet contacts;
  if (fabric || stress || network) {
    Stopwatch w(comm_, seconds_["contacts"]);
    contacts = measured_contacts(dem);
  }
  if (fabric) {
    Fabric f;
    {
      Stopwatch w(comm_, seconds_["fabric"]);
      f = reduce_fabric(comm_, fabric_sums(contacts.pairs, fabric_region_, static_cast<int>(o_.rose_bins)));
    }
    std::string t =
        "# fabric tensor Phi_ij = (1/Nc) sum n_i n_j (Eq. 13) at the end of stage '" + label +
        "': the particle contacts whose contact point lies in " + region_text(fabric_region_) +
        "; eigenvalues descending, v_k the unit eigenvector of eig_k\n"
        "contacts (-),phi_xx (-),phi_yy (-),phi_zz (-),phi_xy (-),phi_xz (-),phi_yz (-),eig_1 (-),"
        "eig_2 (-),eig_3 (-),v1_x (-),v1_y (-),v1_z (-),v2_x (-),v2_y (-),v2_z (-),v3_x (-),v3_y (-),"
        "v3_z (-)\n" +
        std::to_string(f.contacts);
    for (double v : {f.phi[0][0], f.phi[1][1], f.phi[2][2], f.phi[0][1], f.phi[0][2], f.phi[1][2]})
      t += "," + num(v);
    for (double v : f.eigenvalues) t += "," + num(v);
    for (const Vec3 &v : f.eigenvectors) t += "," + num(v.x) + "," + num(v.y) + "," + num(v.z);
    write_text("fabric_" + stage + ".csv", t + "\n");
    std::string r = "# contact-orientation histograms at the end of stage '" + label +
                    "': contacts by the angle of their normal's projection onto each plane (from its first "
                    "axis towards its second), same contacts as fabric_" +
                    stage +
                    ".csv; normals perpendicular to a plane are not in its histogram\n"
                    "angle_lo (deg),angle_hi (deg),xz (contacts),yz (contacts),xy (contacts)\n";
    for (int b = 0; b < f.bins; ++b)
      r += num(180.0 * b / f.bins) + "," + num(180.0 * (b + 1) / f.bins) + "," + std::to_string(f.rose[b]) +
           "," + std::to_string(f.rose[f.bins + b]) + "," + std::to_string(f.rose[2 * f.bins + b]) + "\n";
    write_text("rose_" + stage + ".csv", r);
    done += " fabric (" + std::to_string(f.contacts) + " contacts)";
  }
  if (stress) {
    std::vector<BoxStress> s;
    {
      Stopwatch w(comm_, seconds_["stress"]);
      s = reduce_box_stress(comm_, stress_grid_, stress_sums(stress_grid_, contacts));
    }
    const std::string about =
        " at the end of stage '" + label +
        "': s_ij = (1/V) sum w l_i f_j, compression positive; w the fraction of each contact's branch "
        "segment inside the box; particle pairs, walls, bodies and interface facets\n";
    std::string t = "# Love-Weber stress (Eq. 14)" + about + "# " + grid_text(stress_grid_) + "\n" +
                    kBoxHeader + "," + kStressHeader + "\n";
    for (std::size_t b = 0; b < s.size(); ++b)
      t += box_columns(stress_grid_, b) + "," + stress_columns(s[b]) + "\n";
    write_text("stress_" + stage + ".csv", t);
    done += " stress";
    if (profile_) {
      {
        Stopwatch w(comm_, seconds_["stress_profile"]);
        s = reduce_box_stress(comm_, profile_grid_, stress_sums(profile_grid_, contacts));
      }
      t = "# vertical Love-Weber stress profile (Eq. 14) under the line x = " + num(o_.stress_profile[0]) +
          " m, y = " + num(o_.stress_profile[1]) + " m" + about + "# " + grid_text(profile_grid_) +
          "; rows from the top down\nz (m),z_lo (m),z_hi (m)," + kStressHeader + "\n";
      for (std::size_t b = s.size(); b-- > 0;) {
        const Box bx = profile_grid_.box(b);
        t += num(0.5 * (bx.lo.z + bx.hi.z)) + "," + num(bx.lo.z) + "," + num(bx.hi.z) + "," +
             stress_columns(s[b]) + "\n";
      }
      write_text("stress_profile_" + stage + ".csv", t);
      done += " profile";
    }
  }
  if (porosity) {
    const std::vector<BoxPorosity> p = porosity_of(label, dem, true);
    done += " porosity";
    if (change_to) {
      const std::string from = o_.porosity_change[0];
      const std::vector<BoxPorosity> a = earlier_porosity(from);
      std::string t = "# porosity change from the end of stage '" + from + "' to the end of stage '" + label +
                      "' (exact sphere-box volumes)\n# " + grid_text(porosity_grid_) + "\n" + kBoxHeader +
                      ",porosity_from (-),porosity_to (-),change (-),relative_change (-)\n";
      for (std::size_t b = 0; b < p.size(); ++b) {
        const double d = p[b].porosity - a[b].porosity;
        t += box_columns(porosity_grid_, b) + "," + num(a[b].porosity) + "," + num(p[b].porosity) + "," +
             num(d) + "," + num(a[b].porosity > 0 ? d / a[b].porosity : 0.0) + "\n";
      }
      write_text("porosity_change_" + stage_file_name(from) + "_to_" + stage + ".csv", t);
      done += " porosity_change";
    }
  }
  if (displacement_out) {
    const std::string from = o_.displacement[0];
    const std::string name = "displacement_" + stage_file_name(from) + "_to_" + stage;
    Stopwatch w(comm_, seconds_["displacement"]);
    const ParticleRows rows = particle_rows_by_id(dem);
    std::vector<Vec3> u(rows.size());
    for (std::size_t k = 0; k < rows.size(); ++k) u[k] = rows.x[k] - rows.x_ref[k];
    Hdf5Writer h5(comm_, path(name + ".h5"));
    const std::int64_t n = h5.write("id", rows.id);
    h5.write("radius", rows.radius);
    h5.write("position", xyz(rows.x), 3);
    h5.write("reference_position", xyz(rows.x_ref), 3);
    h5.write("displacement", xyz(u), 3);
    h5.write("rotation", xyz(rows.rot), 3);
    h5.attribute("/", "reference_stage", from);
    h5.attribute("/", "stage", label);
    h5.attribute("/", "units", std::string("m; rotation rad"));
    h5.attribute("time", dem.time());
    h5.close();
    write_text(name + ".xdmf", xdmf_document("displacement",
                                             xdmf_points_grid(name, name + ".h5", n, "position",
                                                              {{"displacement", "displacement", 3},
                                                               {"rotation", "rotation", 3},
                                                               {"radius", "radius", 1},
                                                               {"id", "id", 1, true, 8}}),
                                             false));
    done += " displacement";
  }
  if (displacement_ref) {
    dem.reset_reference_positions();
    done += " displacement_reference";
  }
  if (network) {
    Stopwatch w(comm_, seconds_["network"]);
    const std::string name = "network_" + stage;
    const ParticleStore &ps = dem.particles();
    const std::vector<Vec3> x(ps.x.begin(), ps.x.begin() + ps.n_owned);
    Hdf5Writer h5(comm_, path(name + ".h5"));
    const std::int64_t np = h5.write("position", xyz(x), 3);
    h5.write("radius", std::vector<double>(ps.r.begin(), ps.r.begin() + ps.n_owned));
    h5.write("id", std::vector<std::int64_t>(ps.gid.begin(), ps.gid.begin() + ps.n_owned));
    const std::int64_t nc = write_contact_datasets(h5, comm_, contacts.pairs);
    h5.attribute("/", "stage", label);
    h5.attribute("time", dem.time());
    h5.close();
    const std::string file = name + ".h5";
    // Two documents, as the snapshot series (contacts.xdmf beside particles.xdmf): ParaView then
    // colours each by its own fields.
    write_text(name + "_particles.xdmf",
               xdmf_document(name + "_particles",
                             xdmf_points_grid("particles", file, np, "position",
                                              {{"radius", "radius", 1}, {"id", "id", 1, true, 8}}),
                             false));
    write_text(
        name + ".xdmf",
        xdmf_document(name, nc > 0 ? contact_network_grid("contacts", file, nc) : std::string(), false));
    done += " network (" + std::to_string(nc) + " contacts)";
  }
  if (rank_ == 0)
    std::printf("[measure] '%s':%s in %.3f s -> %s\n", label.c_str(), done.c_str(), MPI_Wtime() - t_start,
                dir_.c_str());
}

}  // namespace fedem
