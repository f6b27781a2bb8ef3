#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/geometry/Domain.hpp"
#include "core/geometry/ParticleArrays.hpp"

namespace liqdem {

// The paper's rigid element types for the torsion strip (Fig. 4), assigned once from the packed
// bed: type 1 touches the base wall, type 2 has its centre above the plate level. "Touching" means
// a gap of at most tolerance x radius, because a settled bed rests on its walls with only elastic
// overlaps. Every other element is left free; types 3 and 4 (the outermost on each y side) change
// as the specimen deforms and are chosen each step by ConfiningPressure.
struct TorsionTyping {
  double base_z = 0;        // base wall height
  double plate_level = 0;   // z above which centres belong to the loading plate
  double tolerance = 0.1;
};

struct TypedElements {
  std::vector<std::uint32_t> base, plate;
};

TypedElements assign_torsion_types(ParticleArrays& particles, const TorsionTyping& typing);

// The plate's load (and a membrane) squeezes the specimen's top up wherever no plate lies over it, and a sloped packing
// can leave a strip of its top below the plate level. Throws std::invalid_argument (context
// first, then where) unless every patch of `patch` x `patch` of the domain's (x, y) holds a
// plate element.
void require_plate_over_every_patch(const ParticleArrays& particles, const Domain& domain,
                                    const std::vector<std::uint32_t>& plate, double patch, const std::string& context);

// Height of the packed bed: the highest particle top above the base.
double bed_height(const ParticleArrays& particles, double base_z);

// Height of the bed's surface above the base: the median over columns (square bins of `bin`
// across x-y) of the highest particle top in each. Unlike bed_height, one grain resting on top
// does not move it.
double bed_surface_height(const ParticleArrays& particles, double base_z, double bin);

}  // namespace liqdem
