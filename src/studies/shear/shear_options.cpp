// Reading the direct-shear study's options (-shear_*), with their ranges.
#include "studies/shear/shear_options.hpp"

#include <petscsys.h>

#include "mpi/error.hpp"
#include "mpi/options.hpp"

namespace fedem {

namespace {

PetscErrorCode read_all(MPI_Comm comm, ShearOptions &s, long long &check_every, long long &max_steps,
                        long long &record_every) {
  PetscFunctionBeginUser;
  PetscOptionsBegin(comm, "", "Direct-shear study (-shear_)", "");
  PetscCall(opt_real(PetscOptionsObject, "-shear_normal_stress", "Normal stress held on the platen (Pa)",
                     &s.normal_stress));
  PetscCall(opt_real(PetscOptionsObject, "-shear_rate", "Speed of the upper half along +x (m/s)", &s.rate));
  PetscCall(opt_real(PetscOptionsObject, "-shear_max_displacement", "Travel of the upper half (m)",
                     &s.max_displacement));
  PetscCall(opt_real(PetscOptionsObject, "-shear_gap",
                     "The upper half is lifted by this before it moves (m); below the smallest diameter",
                     &s.gap));
  PetscCall(opt_real(PetscOptionsObject, "-shear_wall_friction", "Friction of the halves' inner faces (-)",
                     &s.wall_friction));
  PetscCall(opt_real(PetscOptionsObject, "-shear_platen_friction", "Friction of the platen's face (-)",
                     &s.platen_friction));
  PetscCall(opt_real(PetscOptionsObject, "-shear_base_friction",
                     "Friction of the lower half's floor (the container's walls, -dem_walls) (-)",
                     &s.base_friction));
  PetscCall(opt_real(PetscOptionsObject, "-shear_gain", "Platen servo gain (-), in (0, 1]", &s.gain));
  PetscCall(opt_real(PetscOptionsObject, "-shear_max_speed",
                     "Fastest platen motion the servo may ask for (m/s)", &s.max_speed));
  PetscCall(opt_real(PetscOptionsObject, "-shear_rest_speed",
                     "Consolidation: the platen moves slower than this (m/s)", &s.rest_speed));
  PetscCall(opt_real(PetscOptionsObject, "-shear_stress_tolerance",
                     "Consolidation: the platen's stress within this fraction of the target (-)",
                     &s.stress_tolerance));
  PetscCall(opt_real(PetscOptionsObject, "-shear_tolerance",
                     "Consolidation: DE unbalanced-force ratio below this (-)", &s.rule.unbalanced));
  PetscCall(opt_int(PetscOptionsObject, "-shear_check_every", "DE steps between consolidation checks",
                    &check_every));
  PetscCall(opt_int(PetscOptionsObject, "-shear_max_steps",
                    "DE steps the consolidation may take (more is an error)", &max_steps));
  PetscCall(opt_int(PetscOptionsObject, "-shear_record_every", "DE steps between rows of shear.csv",
                    &record_every));
  PetscCall(opt_real(PetscOptionsObject, "-shear_band_diameters",
                     "Shear-zone thickness in mean diameters: the shear rate is -shear_rate over it (-)",
                     &s.band_diameters));
  PetscCall(opt_real(PetscOptionsObject, "-shear_smooth_fraction",
                     "Peak: tau/sigma averaged over this fraction of the travel (-)", &s.smooth_fraction));
  PetscCall(
      opt_real(PetscOptionsObject, "-shear_dilation_fraction",
               "Dilation angle: the platen's rise fitted over this fraction of the travel at the peak (-)",
               &s.dilation_fraction));
  PetscCall(opt_real(PetscOptionsObject, "-shear_residual_fraction",
                     "Residual angle: tau/sigma averaged over the last fraction of the travel (-)",
                     &s.residual_fraction));
  PetscCall(opt_bool(PetscOptionsObject, "-shear_make_packing",
                     "A missing -pack_file is packed by this run (otherwise it is an error)",
                     &s.make_packing));
  PetscOptionsEnd();
  PetscFunctionReturn(0);
}

}  // namespace

ShearOptions read_shear_options(MPI_Comm comm) {
  ShearOptions s;
  long long check_every = s.rule.check_every, max_steps = s.rule.max_steps, record_every = s.record_every;
  FEDEM_PETSC_ALL(read_all(comm, s, check_every, max_steps, record_every));
  OptionErrors e;
  e.require(s.normal_stress > 0, "-shear_normal_stress must be > 0 (Pa)");
  e.require(s.rate > 0, "-shear_rate must be > 0 (m/s)");
  e.require(s.max_displacement > 0, "-shear_max_displacement must be > 0 (m)");
  e.require(s.gap >= 0, "-shear_gap must be >= 0 (m)");
  e.require(s.wall_friction >= 0, "-shear_wall_friction must be >= 0");
  e.require(s.platen_friction >= 0, "-shear_platen_friction must be >= 0");
  e.require(s.base_friction >= 0, "-shear_base_friction must be >= 0");
  e.require(s.gain > 0 && s.gain <= 1, "-shear_gain must be in (0, 1]");
  e.require(s.max_speed > 0, "-shear_max_speed must be > 0 (m/s)");
  e.require(s.rest_speed > 0, "-shear_rest_speed must be > 0 (m/s)");
  e.require(s.stress_tolerance > 0 && s.stress_tolerance < 1, "-shear_stress_tolerance must be in (0, 1)");
  e.require(s.rule.unbalanced > 0, "-shear_tolerance must be > 0");
  e.require(check_every >= 1, "-shear_check_every must be >= 1");
  e.require(max_steps >= 1, "-shear_max_steps must be >= 1");
  e.require(record_every >= 1, "-shear_record_every must be >= 1");
  e.require(s.band_diameters > 0, "-shear_band_diameters must be > 0");
  e.require(s.smooth_fraction >= 0 && s.smooth_fraction < 1, "-shear_smooth_fraction must be in [0, 1)");
  e.require(s.dilation_fraction > 0 && s.dilation_fraction < 1, "-shear_dilation_fraction must be in (0, 1)");
  e.require(s.residual_fraction > 0 && s.residual_fraction <= 1,
            "-shear_residual_fraction must be in (0, 1]");
  e.throw_if_any();
  s.rule.check_every = check_every;
  s.rule.max_steps = max_steps;
  s.record_every = record_every;
  return s;
}

}  // namespace fedem
