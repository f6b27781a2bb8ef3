#pragma once
// Eq. (2) of Meguro & Ravichandran, Fs = i * gamma_w * V, in its two readings. With the excess
// pressure gradient grad P, i * gamma_w = -grad P, so Fs = -grad P * V * factor.
#include <algorithm>
#include <stdexcept>
#include <string>

namespace liqdem {

enum class SeepageForceForm {
  // The paper's: V is the particle volume. Per unit bed volume the particles then carry
  // i gamma_w (1 - n), so a bed heaves at i = Gs - 1, not at Terzaghi's (Gs - 1)(1 - n).
  ParticleVolume,
  // V / (1 - n): the particle's share of the bed volume. The particles carry the whole i gamma_w
  // per unit bed volume (Darcy's momentum balance of the water), which reproduces Terzaghi's
  // critical gradient. Default.
  BedVolume,
};

// Multiplier of -grad P * (particle volume in the cell) for a cell of porosity n. porosity_cap
// keeps cells looser than any granular skeleton (bed surface, boiling) from loading their whole
// head loss onto a few particles, and makes the force vanish continuously as a particle leaves.
inline double seepage_force_factor(SeepageForceForm form, double porosity, double porosity_cap) {
  if (form == SeepageForceForm::ParticleVolume) return 1.0;
  return 1.0 / (1.0 - std::min(porosity, porosity_cap));
}

inline void validate_porosity_cap(double porosity_cap) {
  if (!(porosity_cap > 0.0 && porosity_cap < 1.0))
    throw std::invalid_argument("water seepage porosity_cap must be in (0, 1), got " + std::to_string(porosity_cap));
}

}  // namespace liqdem
