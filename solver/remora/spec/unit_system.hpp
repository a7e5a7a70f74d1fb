#pragma once
// The cgs value of each unit a set of numbers is in: the solver's (units::snapshot_units), or a
// file's, which its Units group states so that readers can attach physical units. The defaults
// say "code units": every quantity is a pure number.

namespace remora {

struct UnitSystem {
    double length_cgs = 1;
    double mass_cgs = 1;
    double time_cgs = 1;
    double temperature_cgs = 1;
    double current_cgs = 1;
};

} // namespace remora
