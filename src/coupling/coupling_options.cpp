#include "coupling/coupling_options.hpp"

#include <string>

#include "mpi/option_table.hpp"

namespace fedem {

CouplingOptions read_coupling_options(MPI_Comm comm) {
  CouplingOptions o;
  Material &m = o.params.interface;
  double smoothing_deg = 30;
  std::string motion = "velocity";
  read_options(
      comm, "Interface facets and the FE-DE coupling (-iface_)",
      {
          {"-iface_young", "Interface contact modulus E of Eq. 5", "Pa", &m.young, Range::greater_than(0)},
          {"-iface_kt_kn", "Interface KT/KN ratio", "-", &m.kt_kn, Range::at_least(0)},
          {"-iface_friction", "Interface friction coefficient", "-", &m.friction, Range::at_least(0)},
          {"-iface_smoothing_angle",
           "Facets sharing a vertex whose normals differ by less than this are one surface", "deg",
           &smoothing_deg, Range::closed_open(0, 90)},
          {"-iface_facet_motion",
           "Facets between FE steps: move with the last FE velocity, or stay at the FE's new positions",
           &motion,
           {"velocity", "fixed"}},
          {"-iface_hold_steps", "DE steps during which the FE bodies are held rigid, then released", "",
           &o.hold_steps, Range::at_least(0)},
      });
  o.params.motion = parse_facet_motion(motion);
  o.params.smoothing_angle = smoothing_deg * 3.14159265358979323846 / 180.0;
  return o;
}

}  // namespace fedem
