#include "coupling/coupling_options.hpp"

#include <petscsys.h>

#include <string>

#include "mpi/error.hpp"
#include "mpi/options.hpp"

namespace fedem {

namespace {

PetscErrorCode read_all(MPI_Comm comm, Material &iface, double &smoothing_deg, std::string &motion,
                        long long &hold_steps) {
  PetscFunctionBeginUser;
  PetscOptionsBegin(comm, "", "Interface facets and the FE-DE coupling (-iface_)", "");
  PetscCall(opt_real(PetscOptionsObject, "-iface_young", "Interface contact modulus E of Eq. 5 (Pa)",
                     &iface.young));
  PetscCall(opt_real(PetscOptionsObject, "-iface_kt_kn", "Interface KT/KN ratio (-)", &iface.kt_kn));
  PetscCall(
      opt_real(PetscOptionsObject, "-iface_friction", "Interface friction coefficient (-)", &iface.friction));
  PetscCall(opt_real(PetscOptionsObject, "-iface_smoothing_angle",
                     "Facets sharing a vertex whose normals differ by less than this are one surface (deg)",
                     &smoothing_deg));
  PetscCall(
      opt_choice(PetscOptionsObject, "-iface_facet_motion",
                 "Facets between FE steps: move with the last FE velocity, or stay at the FE's new positions",
                 {"velocity", "fixed"}, &motion));
  PetscCall(opt_int(PetscOptionsObject, "-iface_hold_steps",
                    "DE steps during which the FE bodies are held rigid, then released (-)", &hold_steps));
  PetscOptionsEnd();
  PetscFunctionReturn(0);
}

}  // namespace

CouplingOptions read_coupling_options(MPI_Comm comm) {
  CouplingOptions o;
  double smoothing_deg = 30;
  std::string motion = "velocity";
  long long hold_steps = o.hold_steps;
  FEDEM_PETSC_ALL(read_all(comm, o.params.interface, smoothing_deg, motion, hold_steps));
  const Material &m = o.params.interface;
  OptionErrors e;
  e.require(hold_steps >= 0, "-iface_hold_steps must be >= 0");
  e.require(smoothing_deg >= 0 && smoothing_deg < 90, "-iface_smoothing_angle must be in [0, 90) deg");
  e.require(m.young > 0, "-iface_young must be > 0");
  e.require(m.kt_kn >= 0, "-iface_kt_kn must be >= 0");
  e.require(m.friction >= 0, "-iface_friction must be >= 0");
  e.throw_if_any();
  o.params.motion = parse_facet_motion(motion);
  o.params.smoothing_angle = smoothing_deg * 3.14159265358979323846 / 180.0;
  o.hold_steps = hold_steps;
  return o;
}

}  // namespace fedem
