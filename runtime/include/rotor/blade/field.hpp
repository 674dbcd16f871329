// The three deformation fields of a blade, shared by the structure, the assembly and the analyses.
#pragma once

namespace rotor {

/// Lag v (inplane, positive toward the leading edge), flap w (positive up), elastic twist phi (nose up).
enum class Field : int { lag = 0, flap = 1, torsion = 2 };

}  // namespace rotor
