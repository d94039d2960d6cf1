// The FE state on a distributed FeMesh: nodal Vecs (displacement, velocity, lumped mass, external
// and internal force), per-group materials, constrained dofs, active element groups, and the
// element operators (internal force, stress, lumped mass). Time stepping is DynamicRelaxation's.
//
// What the coupling (interface facets, force transfer, multiple time stepping) uses:
//   - surface_faces(): the exposed quadrilateral faces of this rank's active cells, each with its
//     4 local node indices (counter-clockwise seen from outside), recomputed on deactivation;
//   - node ids / PETSc global vertex numbers and reference positions from mesh(); current
//     positions of the local nodes (owned and shared) from current_positions();
//   - external_force(): the global force Vec the solver balances; add_external_force_local() sums
//     contributions given at local nodes (any rank that has the node) into the owners.
// Node positions and internal forces are consistent after every step (the local displacement is
// refreshed from the owners at the end of a step).
//
// Rank-count independence: every nodal field assembled from cells or faces (internal force, lumped
// mass, tractions, forces given at local nodes) is summed exactly (ExactAssembly: 128-bit
// fixed-point words, integer sums from the shared nodes to their owners), so a node's value has the
// same bits whatever the partition and whatever order a rank visits its cells in. Element kernels
// are pure and the build has no FMA contraction, so an element gives the same terms anywhere.
// Everything else is computed by the owner of a dof from its own values.
//
// Elements (hex8.hpp): hex8 (the paper's) or hex8_im (incompatible modes, condensed per element:
// 720 bytes of mode data and the 4.6 kB condensed stiffness per cell on top of the 1.6 kB
// geometry). Both have the same lumped mass (the internal modes carry none).
#pragma once
#include <petscvec.h>

#include <array>
#include <vector>

#include "fem/exact_assembly.hpp"
#include "fem/fe_mesh.hpp"
#include "fem/hex8.hpp"
#include "mpi/phase_timer.hpp"

namespace fedem {

struct SurfaceFace {
  PetscInt cell;      // local cell
  int face;           // kHexFaceNodes index
  PetscInt nodes[4];  // local nodes, counter-clockwise seen from outside
};

class FeModel {
 public:
  // Collective. One material per mesh group (mesh.group_names() order). hex8_im is small-strain
  // only (a collective Error with total_lagrangian).
  FeModel(FeMesh &mesh, const std::vector<hex8::Material> &group_materials, hex8::Kinematics kinematics,
          hex8::ElementType element = hex8::ElementType::hex8);
  ~FeModel();
  FeModel(const FeModel &) = delete;
  FeModel &operator=(const FeModel &) = delete;

  FeMesh &mesh() { return mesh_; }
  const FeMesh &mesh() const { return mesh_; }
  MPI_Comm comm() const { return mesh_.comm(); }
  hex8::Kinematics kinematics() const { return kinematics_; }
  hex8::ElementType element() const { return element_; }
  PetscInt owned_dofs() const { return 3 * mesh_.num_owned_nodes(); }

  // Global Vecs (this rank's owned dofs). Mass holds each node's lumped mass on its 3 dofs,
  // times the mass scale.
  Vec displacement() const { return u_; }
  Vec velocity() const { return v_; }
  Vec mass() const { return m_; }
  Vec physical_mass() const { return m_phys_; }
  Vec external_force() const { return f_ext_; }
  Vec internal_force() const { return f_int_; }
  // Local displacement (owned and shared nodes); valid after refresh_local().
  Vec local_displacement() const { return u_local_; }

  // Collective: copies the owners' displacements to every rank that has the node.
  void refresh_local();
  // Collective: internal_force() = assembled element forces of the active cells for the local
  // displacement (summed exactly, in N).
  void compute_internal_force();
  // Collective: adds forces given at local nodes (a local Vec, 3 per node, N) into
  // external_force(). The ranks' entries for a node are summed exactly; an entry that is itself a
  // sum of several contributions is only as order independent as the caller made it, so callers
  // that sum contributions use the ExactSum form below.
  void add_external_force_local(Vec f_local);
  // The same with one exact sum per local dof (3 per local node, in N): the contributions are added
  // into ExactSums by the caller, in any order, on any rank.
  void add_external_force_local(const std::vector<ExactSum> &f_local);
  // Whether a term that cannot be summed exactly (not finite, or beyond ExactSum::kMaxTerm: a
  // diverged state) went into a force assembly on this rank (not collective; DynamicRelaxation
  // checks it on every rank at each residual check and throws a collective Error naming the
  // culprit), and the lowest id of an element whose internal force / of a local node whose given
  // load could not be summed (-1: none).
  bool summed_out_of_range() const { return bad_cell_ >= 0 || bad_node_ >= 0; }
  std::int64_t unsummable_cell() const { return bad_cell_; }
  std::int64_t unsummable_node() const { return bad_node_; }
  // Collective: a local work Vec / global work Vec of the right layout (caller destroys).
  Vec create_local_vec() const;
  Vec create_global_vec() const;

  // --- constraints (collective) ---
  // Fixes the chosen components of the given local nodes at the given displacement (m). A node
  // named by any rank that has it is fixed on its owner, at exactly the value given (if ranks give
  // a node different values, at the midpoint of the largest and the smallest).
  void constrain_local_nodes(const std::vector<PetscInt> &local_nodes, std::array<bool, 3> components,
                             std::array<double, 3> value);
  // The same with a value per node (values[k] for local_nodes[k]); one collective call for any
  // number of nodes, so a field of prescribed displacements costs O(nodes), not a call per node.
  void constrain_local_nodes(const std::vector<PetscInt> &local_nodes, std::array<bool, 3> components,
                             const std::vector<std::array<double, 3>> &values);
  void clear_constraints();
  // Owned-dof flags and values (global Vec array order): constrained = fixed by a boundary
  // condition or frozen because no active element holds the node.
  const std::vector<char> &constrained() const { return constrained_; }
  const std::vector<double> &prescribed() const { return prescribed_; }
  // Sets u = prescribed, v = 0 on the constrained dofs and refreshes the local displacement.
  void apply_constraints();

  // --- element groups ---
  bool group_active(int g) const { return group_active_[g] != 0; }
  bool cell_active(PetscInt c) const { return group_active_[mesh_.cell_group(c)] != 0; }
  // Collective: switches a group's elements off: they contribute no force, mass or stiffness;
  // nodes left without an active element are frozen where they are; the surface is rebuilt.
  void deactivate_group(int g);
  const hex8::Material &material(int g) const { return materials_[g]; }
  const hex8::Lame &lame(PetscInt c) const { return lame_[mesh_.cell_group(c)]; }
  const hex8::Geometry &geometry(PetscInt c) const { return geometry_[c]; }
  // The element stiffness of local cell c as the model applies it (hex8: the fully integrated
  // brick's; hex8_im: the condensed one), and its largest entry (N/m). Small strain (and
  // total-Lagrangian at u = 0).
  void element_stiffness(PetscInt c, double K[24][24]) const;
  double element_stiffness_max_entry(PetscInt c) const;

  // --- mass ---
  // Collective: mass() = s * physical lumped mass (fictitious dynamic-relaxation masses).
  void set_mass_scale(double s);
  double mass_scale() const { return mass_scale_; }
  double total_physical_mass() const;  // kg, exact sum over the nodes (collective)

  // --- geometry and results ---
  const std::vector<SurfaceFace> &surface_faces() const { return surface_; }
  // Collective: the smallest and the largest displacement component i (0, 1, 2) over all nodes (m;
  // min and max are order independent, so the same bits at any rank count).
  std::array<double, 2> displacement_extremes(int i) const;
  // X + u for the local nodes, 3 per node (m). Not collective (uses the local displacement).
  void current_positions(std::vector<double> &x) const;
  // Gauss-averaged Sxx and von Mises per local cell (zero for inactive cells). Not collective.
  std::vector<hex8::Stress> element_stress() const;
  // Consistent nodal forces of a body acceleration g (m/s^2) on the physical mass (gravity), added
  // to external_force() by each owner from its assembled masses (so no sum is involved).
  // Collective in the sense that every rank must call it.
  void add_body_force(const std::array<double, 3> &g);

  PhaseTimer &force_timer() { return force_timer_; }

 private:
  void compute_mass();
  // Collective: reduces the assembly to the owners and stores (INSERT_VALUES) or adds
  // (ADD_VALUES) their totals times inv_unit into the global Vec g.
  void finish_assembly(Vec g, InsertMode mode, double inv_unit = 1);
  void rebuild_surface();
  void rebuild_constrained();

  FeMesh &mesh_;
  ExactAssembly assembly_;  // the accumulators of every nodal assembly (reused)
  hex8::Kinematics kinematics_;
  hex8::ElementType element_;
  std::vector<hex8::Material> materials_;
  std::vector<hex8::Lame> lame_;
  std::vector<hex8::Geometry> geometry_;
  std::vector<hex8::IncompatibleModes> modes_;  // per cell for hex8_im, empty for hex8
  // hex8_im (small strain, linear): each cell's condensed stiffness K_c, 24 x 24 (N/m, 4.6 kB a
  // cell), formed once; the internal force is K_c u.
  std::vector<double> kc_;
  std::vector<char> group_active_;
  Vec u_ = nullptr, v_ = nullptr, m_ = nullptr, m_phys_ = nullptr, f_ext_ = nullptr, f_int_ = nullptr;
  Vec u_local_ = nullptr;
  std::vector<char> fixed_, frozen_, constrained_;
  std::vector<double> fixed_value_, prescribed_;
  std::vector<SurfaceFace> surface_;
  double mass_scale_ = 1;
  std::int64_t bad_cell_ = -1, bad_node_ = -1;
  PhaseTimer force_timer_{"FE internal force"};
};

}  // namespace fedem
