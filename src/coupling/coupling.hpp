// The coupled FE-DE cycle (docs/design.md "One step", docs/model.md section 3.4): particles touch the FE
// surface through interface facets; the facet reactions are summed into the FE nodes and the FE
// solver advances once every n DE steps (multiple time stepping) with the reactions averaged over
// those n steps.
//
// Plugged into DemSystem as its ExternalInteraction (dem does not know fem): every DE step the
// owned particles' facet contacts add their forces, and each contact's reaction goes to the facet
// nodes (Eq. 12) into exact per-node sums on the facet holder. after_dem_step() counts DE steps;
// at every n-th it reduces the sums into the FE owners (PetscSF, integer sums: the same bits at
// any rank count), sets P = P_base + (sum / n), takes one FE step of dt_FE = n dt_DE and sends
// the new node states to the facet holders.
//
// Sub-cycling ([ours], -fe_subcycles k): the FE takes k steps of dt_FE = n dt_DE / k per interval
// instead of one, all under the interval's averaged force, so the FE masses need a k^2 smaller
// scale for the same n (the alternative to scaling them). The exchange (reduction, broadcast,
// skin check) stays once per interval. The facets follow the k steps' central-difference path,
// piecewise: at DE step j of the interval they are on sub-step m = floor(j k / n), at
// X + u^(m) + (j dt_DE - m dt_FE) v^(m+1/2), and the contact law sees v^(m+1/2); the path is
// continuous (segment m ends where m+1 starts, the last where the next interval starts) and its
// positions are computed from each segment's start, not accumulated. k = 1 is the single-step
// cycle below, bit for bit. Checkpoints of a sub-cycled run are refused (collective error): the
// coupled checkpoint holds one segment per node.
//
// Facets between FE steps: moved with the last FE velocity ([ours], the default). The explicit FE
// step from t_k takes the nodes from u_k to u_k+1 = u_k + dt_FE v_k+1/2, so over the next n DE
// steps the facets follow x(t_k + tau) = X + u_k + tau v_k+1/2, exactly the central-difference
// path: they arrive at the FE's u_k+1 when the next FE step starts, the particles see no jump of
// the surface (a held surface would jump by dt_FE v every n steps, an impulse into every touching
// particle), and the contact law sees the surface velocity v_k+1/2 at the contact point. The
// forces gathered over [t_k, t_k+1] enter the FE step at t_k+1: the usual half-interval lag of
// staggered multiple time stepping. -iface_facet_motion fixed holds them at u_k+1 instead
// (surface velocity zero), for comparison.
//
// Facet holders (FacetExchange) are chosen at every DEM neighbour rebuild: a rank holds the facets
// within r_max + skin of its slab. Between rebuilds particles move less than skin/2 (DEM) and
// facets less than skin/2 (checked after every FE step against their positions at the rebuild; a
// larger motion asks the DEM for a rebuild), so every contact is among the candidates.
//
// Rigid hold (a geogrid during packing): while held, the FE solver does not step and the facets
// stay where they are; the gathered reactions are still reduced (last_interval_force() reports
// them) and then dropped, so a release starts from the forces of the released state only.
//
// Bitwise rank independence: facet positions are the FE owners' bits; a particle's facet forces
// are summed in facet-id order (FacetContacts); nodal forces are exact sums. With the FE solver's
// own exact assembly a coupled run is the same at any np.
#pragma once
#include <petscvec.h>

#include <string>
#include <vector>

#include "coupling/facet_contacts.hpp"
#include "coupling/facet_exchange.hpp"
#include "coupling/facet_grid.hpp"
#include "dem/dem_system.hpp"
#include "dem/external_interaction.hpp"
#include "fem/dynamic_relaxation.hpp"
#include "fem/fe_model.hpp"
#include "mpi/phase_timer.hpp"

namespace fedem {

enum class FacetMotion { velocity, fixed };
FacetMotion parse_facet_motion(const std::string &s);

struct CouplingParams {
  int substeps = 1;   // n: DE steps per FE interval
  int subcycles = 1;  // k: FE steps per interval (dt_FE = n dt_DE / k)
  FacetMotion motion = FacetMotion::velocity;
  Material interface = interface_material();
  double smoothing_angle = 0.5235987755982988;  // rad (particle_facet.hpp)
};

class Coupling : public ExternalInteraction {
 public:
  // Collective. `dr` is set up here for dt_FE = n dt_DE (a collective error if that cannot be
  // stable with the mass scaling chosen). The model's current external force (body forces, loads)
  // is kept as P_base. Plugs itself into `dem` (the next DE step distributes the facets), unless
  // `attach` is false: a restart then calls restore(), which attaches it to the restored lists.
  Coupling(DemSystem &dem, FeModel &model, DynamicRelaxation &dr, const CouplingParams &p,
           bool attach = true);
  ~Coupling() override;
  Coupling(const Coupling &) = delete;
  Coupling &operator=(const Coupling &) = delete;

  // Collective: after every dem.step().
  void after_dem_step();
  // Collective: hold the FE bodies rigid (true) or let them move (false).
  void hold(bool rigid) { held_ = rigid; }
  bool held() const { return held_; }

  int substeps() const { return p_.substeps; }
  int subcycles() const { return p_.subcycles; }
  double fe_dt() const { return fe_dt_; }        // one FE step, n dt_DE / k (s)
  double interval() const { return interval_; }  // n dt_DE (s)
  std::int64_t fe_steps() const { return fe_steps_; }
  int steps_in_interval() const { return j_; }

  // --- measurements (collective) ---
  // Totals over all ranks of the last DE step: force of the facets on the particles, and force of
  // the particles on the FE nodes (Eq. 12 contributions); action = -reaction. Summed from the
  // step's records when called: valid after a step, not after a rebuild outside one (adding or
  // removing particles, a restore), whose carried records hold no force.
  Vec3 step_force_on_particles() const;
  Vec3 step_force_on_nodes() const;
  // Total of the averaged interface force applied at the last FE step (N), or gathered at the last
  // interval while held.
  Vec3 last_interval_force() const;
  std::int64_t contact_count() const;      // kept particle-facet contacts, last step
  std::int64_t held_facets_total() const;  // facets held over all ranks (a facet near a slab face
                                           // counts on each rank holding it)

  // Collective: the reaction sums gathered since the last FE step, for this rank's owned FE nodes
  // (every holder's share reduced into them), in ascending node id. Exact: reducing them early
  // changes nothing, so a checkpoint can store them and a test can compare them bitwise.
  struct NodeSums {
    std::int64_t node;
    ExactSum f[3];
  };
  std::vector<NodeSums> interval_sums();

  // Everything of the cycle a restart needs besides the DEM and FE states (the facet contact
  // springs travel with the particles in the DEM's records): where in the multiple-time-stepping
  // interval the run is, the hold flag, and per FE node (ascending node id) the interval's path
  // (start, velocity), the positions the facets were distributed at (they decide when the DEM
  // rebuilds, so a restart must keep them) and the reaction sums gathered so far.
  struct State {
    std::int64_t fe_steps = 0;
    int steps_in_interval = 0;
    bool held = false;
    Vec3 last_interval_force;
    std::vector<std::int64_t> node;
    std::vector<Vec3> start, velocity, distributed;
    std::vector<ExactSum> sums;  // 3 per node
  };
  // Collective: this rank's owned nodes. A collective Error for a sub-cycled run (k > 1).
  State state();
  // Collective: `s` holds (at least) every node this rank owns, in ascending node id (for example
  // all nodes, read by every rank: the FE mesh is small next to the particles). Then attaches to
  // the DEM as it is (DemSystem::attach_external, after its restore_state()), which distributes
  // the facets at the restored distribution positions and hands over the carried springs.
  void restore(const State &s);

  const FacetExchange &exchange() const { return exchange_; }
  const FacetContacts &contacts() const { return contacts_; }
  const std::vector<PhaseTimer *> &timers() const { return timers_; }

  // --- ExternalInteraction ---
  void save_histories(std::vector<ExternalHistory> &out) const override;
  void rebuilt(const DemSystem &dem, const std::vector<ExternalHistory> &carried) override;
  void add_forces(const DemSystem &dem, Vec3 *f, Vec3 *t) override;
  void normal_forces(std::vector<double> &fn) const override;
  void contacts(std::vector<Contact> &out) const override;

 private:
  void fe_step();
  void owned_positions(std::vector<Vec3> &x) const;  // X + u per root
  void owned_velocities(std::vector<Vec3> &v) const;
  void apply_interface_force();
  void flush_leaf_sums();
  ParticleSpan span(const DemSystem &dem) const;
  int segment(int j) const { return j * p_.subcycles / p_.substeps; }  // sub-step of DE step j
  void set_facet_velocities(int m);
  void broadcast_path();

  DemSystem &dem_;
  FeModel &model_;
  DynamicRelaxation &dr_;
  CouplingParams p_;
  double fe_dt_ = 0, interval_ = 0, margin_ = 0;
  FacetExchange exchange_;
  FacetGrid grid_;
  FacetContacts contacts_;
  Vec p_base_ = nullptr, x_global_ = nullptr, x_local_ = nullptr;
  std::vector<double> x_local_copy_;
  bool held_ = false, distributed_ = false, keep_distribution_ = false;
  int j_ = 0;  // DE steps since the last FE step
  std::int64_t fe_steps_ = 0;

  // Per root (owned FE node): the interval's path (start and velocity of each of the k sub-steps,
  // [sub-step][root]), positions at the last distribution, and the interval's reduced force sums
  // (3 per root).
  std::vector<std::vector<Vec3>> root_start_, root_vel_;
  std::vector<Vec3> root_dist_;
  std::vector<ExactSum> root_sum_;
  // Per held node slot: the same path, current positions, and this rank's sums; the sub-step whose
  // velocities the facets have (-1: none set since the path changed).
  std::vector<std::vector<Vec3>> leaf_start_, leaf_vel_;
  std::vector<Vec3> leaf_x_;
  int facet_segment_ = -1;
  std::vector<ExactSum> leaf_sum_;
  std::vector<NodalForce> nodal_;  // the last step's (read by step_force_on_nodes)
  Vec3 last_interval_force_;

  PhaseTimer t_contact_{"IFACE contacts"}, t_exchange_{"IFACE exchange"}, t_fe_{"FE step"};
  std::vector<PhaseTimer *> timers_{&t_contact_, &t_exchange_, &t_fe_};
};

}  // namespace fedem
