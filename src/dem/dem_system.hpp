// The distributed DEM engine: particles in x-slabs with ghost layers, a cell-grid Verlet list,
// contact forces (Eq. 4-10), walls, gravity, Cundall local damping, leapfrog integration.
//
// One step (docs/design.md, DEM part):
//   1. if any particle moved more than skin/2 since the last rebuild (a global decision):
//      migrate, rebalance the slabs now and then, exchange ghosts, rebuild the neighbour lists;
//      otherwise refresh the ghosts' positions and velocities;
//   2. pair and wall forces; 3. integrate the owned particles.
//
// Rank-count independence (bitwise): every pair is evaluated with A = the lower global id, and the
// pairs are visited in a canonical order, (global cell index, global id) of the first particle
// and then the fixed cell stencil, which is the same on every rank. A particle's force is therefore
// summed over the same partners in the same order at any np, and ghosts carry the owner's bits.
//
// Sources: dem_system.cpp (set-up, state export and restore, rebuild, step, integration),
// bodies.cpp (rigid bodies: faces, materials, motion, loads), neighbor_list.cpp (cell grid, sort, lists),
// migration.cpp (packing, migration, load balance, ghosts, domain check), force_loop.cpp (pair, wall and
// external forces; contact_batch.hpp), dem_measurements.cpp (counts, energy, weight, unbalanced force, wall
// forces, contacts, memory).
#pragma once
#include <mpi.h>

#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <vector>

#include "dem/body.hpp"
#include "dem/contact_records.hpp"
#include "dem/external_interaction.hpp"
#include "dem/material.hpp"
#include "dem/pair_list.hpp"
#include "dem/particle_store.hpp"
#include "dem/wall.hpp"
#include "mpi/exact_sum.hpp"
#include "mpi/neighbor_exchange.hpp"
#include "mpi/phase_timer.hpp"
#include "mpi/slab_decomposition.hpp"

namespace fedem {

struct Box {
  Vec3 lo, hi;
};

struct DemParams {
  double dt = 0.0;         // s; 0: P-wave estimate dt_safety * min r sqrt(rho/E)
  double dt_safety = 0.3;  // of the P-wave estimate
  double damping = 0.2;    // Cundall local damping lambda
  double viscous = 0.0;    // background viscous damping c (1/s): v <- v / (1 + c dt) each step
  Vec3 gravity{0.0, 0.0, -9.81};
  double skin = 0.0;                // Verlet skin, m; 0: 0.2 * mean radius
  bool rolling = true;              // rolling resistance (Eq. 8-10) between particles
  int balance_every = 20;           // rebuilds between load-balance checks; 0: never
  double balance_tolerance = 1.05;  // rebalance when max/mean slab work exceeds this
  // Work of a particle: 1 + its list pairs (count: reproducible slabs), or that scaled by the
  // seconds its rank spent in forces and integration per unit of it since the last check (time:
  // follows cores of unequal speed, as LAMMPS' `fix balance ... weight time`). Results are
  // bitwise the same either way; only the slab boundaries differ.
  bool balance_by_time = false;
  Box domain;                  // particles must stay inside (walls bound it)
  double domain_margin = 0.0;  // m a particle may leave the domain by before it is an error
};

struct ParticleInit {
  std::int64_t gid = 0;
  int mat = 0;
  double r = 0;
  Vec3 x, v, w;
};

// The complete state of a DemSystem between two steps, as plain data: what a checkpoint holds.
// Everything else the engine keeps (masses, cell grid, neighbour lists, ghost plan) is derived
// from it. Scalars are the same on every rank; particles are columns of one rank's share.
struct DemState {
  std::int64_t step = 0;
  double time = 0;                     // s
  double dt = 0;                       // s
  double skin = 0;                     // Verlet skin the lists were built with, m
  double max_radius = 0;               // the cell size and ghost width follow from it, m
  std::int64_t rebuilds = 0;           // the load-balance schedule counts them
  std::int64_t last_rebuild_step = 0;  // step count at the last rebuild (information)
  bool need_rebuild = false;           // the next step rebuilds
  double max_imbalance = 1.0;
  std::vector<double> slab_bounds;  // ranks + 1 entries (the ends infinite)

  std::vector<std::int64_t> id;
  std::vector<int> mat;
  std::vector<double> r;
  std::vector<Vec3> x, v, w, x_ref, rot, x_build;
  // Contact histories carried by particle k: [records.offset[k], records.offset[k + 1]), keyed by
  // partner (contact_records.hpp: particle ids, walls, the ExternalInteraction's keys).
  ContactRecords records;
  // The bodies' motion (the same on every rank): displacement, velocity, displacement at the last
  // rebuild, motion law. Empty: the bodies are left as the system has them (a packing read into a
  // study that defines its own).
  std::vector<Body> bodies;
  double freeze_level = -std::numeric_limits<double>::infinity();  // set_freeze_level()

  std::size_t size() const { return id.size(); }
  void clear();  // the particles and records (the scalars stay)

  // Particle k with its records as doubles, for moving particles between ranks (ids as raw bits;
  // the layout DemSystem's migration uses): packed_size(k) values.
  static constexpr std::size_t kPackedHead = 3 + 6 * 3 + 1, kPackedRecord = 7;
  std::size_t packed_size(std::size_t k) const {
    return kPackedHead + kPackedRecord * (records.offset[k + 1] - records.offset[k]);
  }
  double *pack(std::size_t k, double *out) const;  // returns the end of what it wrote
  const double *unpack(const double *in);          // appends one particle; returns the end
};

struct DemCounts {
  std::int64_t particles = 0;
  std::int64_t contacts = 0;  // particle-particle contacts (each once)
  std::int64_t wall_contacts = 0;
  std::int64_t list_pairs = 0;  // neighbour-list pairs (each once)
};

struct ContactBatch;  // the force loop's scratch (contact_batch.hpp)

class DemSystem {
 public:
  DemSystem(MPI_Comm comm, const DemParams &p, MaterialTable particle_materials,
            std::vector<Material> wall_materials, std::vector<Wall> walls);
  ~DemSystem();

  // Collective: every rank gives any subset of the particles (for example rank 0 all of them);
  // they are sent to their owners, the slabs are balanced and the first neighbour list built.
  void set_particles(const std::vector<ParticleInit> &mine);
  // Collective: a system that starts without particles (a packing adds them layer by layer): the
  // cell grid and ghost width are set for particles up to `max_radius`, the skin from
  // `mean_radius` (unless -dem_skin), the P-wave time step from `min_radius` (unless -dem_dt).
  void start_empty(double max_radius, double mean_radius, double min_radius);
  // Collective: adds particles (each rank any subset; ids must be new) to the running system,
  // with no contact history; the lists are rebuilt at once. Particles larger than the largest so
  // far enlarge the cell grid and the ghost width.
  void add_particles(const std::vector<ParticleInit> &mine);
  // Collective: removes the owned particles for which remove(id, x, r) is true, with their contact
  // histories (their partners' records of them are dropped at the next rebuild); the lists are
  // rebuilt at once. Returns how many were removed over all ranks.
  std::int64_t remove_particles(const std::function<bool(std::int64_t, Vec3, double)> &remove);
  // Collective: new particle materials (the same count; masses follow their density), e.g.
  // Table 1 with friction after a frictionless packing. Histories are kept; the lists are rebuilt
  // at the next step.
  void set_particle_materials(const std::vector<Material> &materials);
  // Collective (every rank the same value): particles wholly below `z` at a neighbour rebuild
  // are frozen from then on: still, not integrated, and their pairs with each other left out of the
  // force loop (a packing's settled lower layers). -infinity (the default): none. The next step
  // rebuilds.
  void set_freeze_level(double z) {
    freeze_level_ = z;
    need_rebuild_ = true;
  }
  double freeze_level() const { return freeze_level_; }
  // Cundall local damping lambda from now on (collective in effect: every rank the same value).
  void set_damping(double lambda) { p_.damping = lambda; }
  // Background viscous damping c (1/s) from now on (the same on every rank): each step the
  // velocities and spins are divided by 1 + c dt. A packing aid (it stops a frictionless layer's
  // slow sloshing); 0 (the default) leaves the step untouched.
  void set_viscous_damping(double c) { p_.viscous = c; }
  // The time step from now on (s, > 0, the same on every rank): a packing with softer contacts
  // takes a longer one (-pack_young). The mid-step velocities carry over unchanged.
  void set_dt(double dt);
  // Collective: the reference positions of the displacement output become the current ones.
  void reset_reference_positions();

  // --- rigid bodies (body.hpp). Body 0 is the box: the walls given to the constructor. ---
  // Collective (every rank the same call): a new body of `faces` (their current positions) with
  // contact material `material` (used as given for its contacts with particles); moments are taken
  // about `reference`. Returns its index. The next step rebuilds the lists.
  int add_body(const std::string &name, const std::vector<Wall> &faces, const Material &material,
               Vec3 reference);
  // The same with one material per face (`materials[k]` for faces[k]), and the faces whose loads
  // a servo sees (`servo_faces`: indices into `faces`; empty: all of them). body_load() reports
  // either.
  int add_body(const std::string &name, const std::vector<Wall> &faces,
               const std::vector<Material> &materials, Vec3 reference, const std::vector<int> &servo_faces);
  // Collective: the body moves by `motion` from now on (its time and displacement now are the
  // law's start).
  void set_body_motion(int body, const BodyMotion &motion);
  // Collective (every rank the same call): moves the body by `d` at once, its motion law going on
  // from there (the direct-shear box's upper half lifted to open the gap). The next step rebuilds.
  void shift_body(int body, Vec3 d);
  // Collective: the contact material of every face of the body.
  void set_body_material(int body, const Material &material);
  int body_count() const { return static_cast<int>(bodies_.size()); }
  const Body &body(int k) const { return bodies_[k]; }
  // Collective: what the particles exerted on body k in the last step (exact sums: the same bits
  // at any rank count): on all its faces, or (`servo_faces`) on the faces its servo sees.
  BodyLoad body_load(int k, bool servo_faces = false) const;

  // This rank's share of the state (its owned particles, in storage order, with the records of
  // their current contact histories: pairs in list order, then walls, then the ExternalInteraction's
  // save_histories()) and the global scalars. Not collective. Changes nothing: a run that exports
  // its state goes on bitwise as if it had not.
  void export_state(DemState &s) const;
  // Collective: replaces everything by `mine`, each rank giving any subset of the particles (each
  // particle on one rank, for example an even split of an id-sorted checkpoint). Call it instead
  // of set_particles() on a system constructed with the run's options; set_external() first, if
  // any. The slab bounds are the state's if it has this rank count, otherwise balanced anew.
  //
  // Bitwise restart: every pair is evaluated in a canonical order that follows the particles'
  // cells at the last rebuild. So ownership, ghost selection, cell binning and the pair and wall
  // candidate tests are all done with x_build (the positions at the last rebuild), and x_build is
  // kept: the lists are those the interrupted run had, at any rank count, with the histories
  // from the records. need_rebuild is the state's (if set, the next step rebuilds normally; the
  // old lists are rebuilt all the same, because that rebuild's load balance weighs each particle
  // by its pairs in them), and so is the rebuild counter (the load-balance schedule). The time step is
  // -dem_dt if set (DemParams::dt > 0), else the state's; the skin and maximum radius are the state's.
  void restore_state(const DemState &mine);
  // The clock (step count, simulated time) set to these values, the state left as it is: a state
  // restored within a run (app/held_state.hpp) keeps the run's clock, so that the step numbers of
  // snapshots and checkpoints go on rising. A prescribed motion keeps its phase (its start time
  // moves with the clock); nothing else depends on the clock. Every rank the same values.
  void set_clock(std::int64_t step, double time);

  void step();
  // Collective: copies the owners' current positions and velocities into the ghosts (a step
  // does this itself before computing forces; measurements and tests may need it after one).
  void sync_ghosts() { refresh_ghosts(); }
  // Measurements that read ghosts call this first: after a step's integration the ghosts hold
  // the positions of the step before (collective; every rank has the same flag).
  void ensure_ghosts_current() {
    if (!ghosts_current_) refresh_ghosts();
  }
  // The next step rebuilds (migration, ghosts, lists) whatever the displacements; collective
  // in effect: call it on every rank (a restart, a change of walls, or a test).
  void force_rebuild() { need_rebuild_ = true; }
  // Replaces the clock of the time-weighted balance (seconds of work of this rank so far, non-
  // decreasing): tests give ranks unequal speeds with it.
  void set_work_clock(std::function<double()> clock) {
    work_clock_ = std::move(clock);
    work_clock_at_balance_ = work_clock_();
  }
  // Collective: plugs in forces from outside the DEM (the coupling's interface facets; see
  // external_interaction.hpp), or removes them (nullptr). The next step rebuilds.
  const ExternalInteraction *external() const { return external_; }
  void set_external(ExternalInteraction *e) {
    external_ = e;
    need_rebuild_ = true;
  }
  // Collective: plugs in an interaction that joins the lists as they are (a restart: the lists
  // were just rebuilt by restore_state() and the interaction's histories are in the records):
  // it is handed the carried histories at once, and nothing else changes.
  void attach_external(ExternalInteraction *e) {
    external_ = e;
    hand_histories_to_external();
  }
  void run(std::int64_t nsteps) {
    for (std::int64_t k = 0; k < nsteps; ++k) step();
  }

  double dt() const { return dt_; }
  std::int64_t step_count() const { return step_; }
  double time() const { return time_; }
  const DemParams &params() const { return p_; }
  double skin() const { return skin_; }
  double ghost_width() const { return ghost_width_; }
  double max_radius() const { return rmax_; }  // over all particles at set_particles (m)
  MPI_Comm comm() const { return comm_; }
  const ParticleStore &particles() const { return ps_; }
  ParticleStore &particles() { return ps_; }
  const SlabDecomposition &slabs() const { return *slabs_; }
  const std::vector<Wall> &walls() const { return walls_; }
  const MaterialTable &materials() const { return mats_; }

  // Collective measurements.
  DemCounts counts() const;
  Vec3 total_momentum() const;
  double kinetic_energy() const;  // translational + rotational, J; the same bits at any np
  double weight() const;          // of all particles along -gravity.z, N; an exact sum (any np)
  // Mean |net force| over particles / mean normal contact force (particle and wall contacts;
  // YADE's unbalanced-force idea). Bitwise the same at any rank count.
  double unbalanced_force_ratio();
  // The same over the particles whose centres lie within `radius` of the line along y through
  // (x, z) (a strip footing's mechanism), and the particle and wall contacts there (pairs by the
  // midpoint of their centres; the interface facets' contacts are left out: they have no place in
  // ExternalInteraction::normal_forces). Collective; bitwise the same at any rank count.
  double unbalanced_force_ratio_near(double x, double z, double radius);
  // Total force exerted by the particles on wall k during the last step, N (collective; exact).
  Vec3 wall_force(int k) const;
  std::int64_t rebuild_count() const { return rebuilds_; }
  std::int64_t last_rebuild_step() const { return last_rebuild_step_; }
  bool rebuild_pending() const { return need_rebuild_; }
  // True while restore_state() hands the histories to the ExternalInteraction (its rebuilt()):
  // the lists are then those of the last rebuild, and a bitwise restart needs the interaction's
  // candidates from x_build too (equal to x at an ordinary rebuild) and its own checkpointed state.
  bool restoring() const { return restoring_; }
  double max_imbalance_seen() const { return max_imbalance_; }

  // Owned particles' contacts for output: pairs with the lower-id particle owned here (each pair
  // once over all ranks).
  struct ContactView {
    std::int64_t id_a, id_b;
    Vec3 branch;  // xB - xA, m
    double fn;    // N
    Vec3 ft;      // tangential force on B, N
  };
  std::vector<ContactView> contacts();
  // Owned particles' wall contacts, as contacts() reports pairs: the normal force kn*overlap at
  // the current positions, the tangential force of the last step's history. Not collective.
  struct WallContactView {
    std::int64_t id;
    int wall;
    Vec3 point;  // the middle of the overlap, m
    Vec3 force;  // on the particle, N
  };
  std::vector<WallContactView> wall_contacts() const {
    std::vector<WallContactView> out;
    for (std::size_t m = 0; m < wl_i_.size(); ++m) {
      const std::uint32_t i = wl_i_[m], wi = wl_w_[m];
      const FaceGap g = face_gap(walls_[wi], ps_.x[i]);
      const double dn = ps_.r[i] - g.distance;
      if (!(dn > 0)) continue;
      const PairMaterial &pm = wall_pair_[wi * mats_.count() + ps_.mat[i]];
      const double fn = normal_stiffness(pm.young_a, ps_.r[i], pm.young_b, ps_.r[i]) * dn;
      // sphere_wall: the force on the particle is -(fn n + ft), n from the centre to the face.
      out.push_back({ps_.gid[i], static_cast<int>(wi), ps_.x[i] + (ps_.r[i] - 0.5 * dn) * g.n,
                     -(fn * g.n) - wl_ft_[m]});
    }
    return out;
  }

  const std::vector<PhaseTimer *> &timers() const { return timer_list_; }
  std::size_t memory_bytes() const;  // this rank's particle, list and history arrays

  // The P-wave estimate of docs/model.md for the particles held now (collective).
  double pwave_dt() const;

 private:
  // By source file. `at_build` (sort_and_build_lists, exchange_ghosts): select, bin and test with
  // x_build instead of x (restore_state).
  // dem_system.cpp
  void set_grid();
  void set_mass(std::size_t i);
  // New particles: each to the owner of its position (kInitValues numbers per particle: id,
  // material, radius, x, v, w; collective), and one received row appended as an owned particle.
  static constexpr int kInitValues = 12;
  std::vector<double> send_to_owners(const std::vector<ParticleInit> &mine) const;
  void append_received(const double *in);
  void rebuild();
  // The rebuild after the records were collected and the ghosts dropped: domain check, migration,
  // ghosts, lists.
  void finish_rebuild();
  void collect_records(ContactRecords &out, std::vector<ExternalHistory> &ext_scratch) const;
  void build_records();
  void hand_histories_to_external();
  void integrate();
  // dem_measurements.cpp: the unbalanced-force ratio of the particles at positions `within` accepts.
  template <class Within>
  double unbalanced_ratio(Within within, bool with_external);
  // bodies.cpp: faces placed at origin + displacement; prescribed motion before the forces, servos
  // after the integration; the per-face contact parameters and force sums.
  void place_faces(int body, Vec3 displacement);
  void move_prescribed_bodies();
  void move_servo_bodies();
  void set_wall_pairs();
  // neighbor_list.cpp
  std::int64_t cell_key(Vec3 x, int &ix, int &iy, int &iz) const;
  void sort_and_build_lists(bool at_build);
  // migration.cpp
  void pack_particle(std::size_t i, std::vector<double> &out, bool with_ref, bool with_wall_records) const;
  void reserve_for_received(bool with_ref);
  void append_particle(const double *&in, bool with_ref);
  void check_domain() const;
  template <class Keep, class Drop>
  std::size_t compact_owned(Keep keep, Drop drop);
  void migrate();
  void balance();
  void exchange_ghosts(bool at_build);
  void refresh_ghosts();
  // force_loop.cpp
  void compute_forces();
  void note_deep_overlap(const ContactBatch &c, int m);

  MPI_Comm comm_;
  int rank_ = 0, nranks_ = 1;
  DemParams p_;
  MaterialTable mats_;
  std::vector<Material> wall_mats_;
  std::vector<Wall> walls_;
  std::vector<PairMaterial> wall_pair_;  // [wall * nmat + particle material]
  std::vector<Vec3> wall_origin_;        // each wall's point where its body had zero displacement
  std::vector<Body> bodies_;
  ParticleStore ps_;
  std::vector<char> permute_buffer_;
  ContactRecords records_;
  std::vector<std::size_t> record_row_;  // storage index -> row in records_ (after re-sorting)
  std::unique_ptr<SlabDecomposition> slabs_;

  double dt_ = 0, time_ = 0, skin_ = 0, ghost_width_ = 0, rmax_ = 0;
  std::int64_t step_ = 0, rebuilds_ = 0, last_rebuild_step_ = 0;
  bool need_rebuild_ = true;
  bool ghosts_current_ = false;
  bool restoring_ = false;
  double max_imbalance_ = 1.0;

  // Global cell grid (same origin and size on every rank; local x range only).
  double cell_ = 0;
  int nx_ = 1, ny_ = 1, nz_ = 1, ix0_ = 0, nxl_ = 1;
  std::vector<std::uint32_t> cell_start_, cell_of_, order_;
  std::vector<std::uint8_t> cell_live_;  // per local cell: holds a particle that is not frozen

  // Half neighbour list in canonical order, each pair oriented A = lower global id.
  PairList pairs_;
  // Wall candidates: (owned particle, wall), in particle then wall order.
  std::vector<std::uint32_t> wl_i_, wl_w_;
  std::vector<Vec3> wl_ft_;

  // Ghost plan: owned indices sent to the left / right neighbour every step.
  std::vector<std::uint32_t> ghost_send_[2];
  std::size_t ghost_recv_count_[2] = {0, 0};
  NeighborBuffers buf_;

  // Seconds of force and integration work of this rank so far (the time-weighted balance);
  // replaceable for tests, which cannot control a core's speed.
  std::function<double()> work_clock_;
  double work_clock_at_balance_ = 0;
  // Scratch of the batched force loop (compute_forces), zeroed: the padding lanes of a batch
  // always hold finite values.
  std::unique_ptr<ContactBatch> batch_;

  // Per-step sums for measurements (this rank's share).
  std::int64_t n_contacts_ = 0, n_wall_contacts_ = 0;
  // Per wall, this rank's share of the last step's load on it: force (3), moment about its body's
  // reference (3), normal stiffness (1), as exact sums; and its contact count.
  static constexpr int kWallSums = 7;
  // The faces of servo bodies are summed in the force loop (the servo reads them every step); the
  // other walls' terms are kept and summed when a load is asked for (finish_wall_sums: the same
  // exact sums, which do not depend on the order of their terms). On the N = 2 footing demo this
  // took the wall loop from 0.25 to 0.16 M cycles a step (a quarter of its grains touch a wall).
  mutable std::vector<ExactSum> wall_sums_;
  std::vector<std::int64_t> wall_contacts_count_;
  struct WallTerms {
    std::uint32_t wall;
    double t[kWallSums];
  };
  mutable std::vector<WallTerms> wall_terms_;
  std::vector<char> wall_eager_;  // per wall: a servo body's face (summed in the loop)
  void finish_wall_sums() const;
  std::vector<int> servo_bodies_;  // scratch of move_servo_bodies (no per-step allocation)
  std::vector<ExactSum> servo_sums_;
  ExternalInteraction *external_ = nullptr;
  std::vector<ExternalHistory> ext_hist_;  // scratch of a rebuild
  std::vector<double> acc2_;               // |net acceleration|^2 of the owned particles in the last step
  bool acc2_reset_ = false;                // a rebuild reordered the particles: acc2_ is zeroed

  // Test hook FEDEM_TEST_NAN_VELOCITY=<id>:<step>: particle <id>'s velocity becomes NaN in step
  // <step> (counted from 1), so that a test sees the run stop on it.
  std::int64_t nan_hook_id_ = -1, nan_hook_step_ = -1;
  double freeze_level_ = -std::numeric_limits<double>::infinity();
  std::vector<std::uint8_t> frozen_;   // per particle held (owned and ghosts), from the last rebuild
  std::vector<std::uint32_t> moving_;  // the owned particles not frozen, ascending (the integrator's)
  // The first overlap beyond a radius this rank saw (a message; the next rebuild reports it).
  std::string deep_overlap_;

  PhaseTimer t_neigh_{"DEM neighbour"}, t_force_{"DEM forces"}, t_integ_{"DEM integrate"},
      t_migrate_{"DEM migrate"}, t_ghost_{"DEM ghosts"}, t_sync_{"DEM sync"};
  std::vector<PhaseTimer *> timer_list_{&t_neigh_, &t_force_, &t_integ_, &t_migrate_, &t_ghost_, &t_sync_};
};

// Mass of a sphere (its moment of inertia is 0.4 m r^2: DemSystem::set_mass).
inline double sphere_mass(double r, double density) {
  return density * (4.0 / 3.0) * 3.14159265358979323846 * r * r * r;
}

}  // namespace fedem
