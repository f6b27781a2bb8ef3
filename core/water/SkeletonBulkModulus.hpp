#pragma once
// Drained bulk modulus of the grain skeleton from its contact network, for Skempton's B
// (SkemptonB.hpp): the affine (Voigt) estimate K = sum_c kn_c |l_c|^2 / (9 V) over the touching
// pairs c (branch vector l_c between the centres, normal stiffness kn_c) in the volume V.
#include "core/contact/ContactLaw.hpp"
#include "core/contact/NeighbourList.hpp"
#include "core/geometry/ParticleArrays.hpp"

namespace liqdem {

// Under a uniform volumetric strain eps_v every branch vector shortens by eps_v l / 3, so a
// contact adds kn eps_v l / 3 of normal force and, by Love-Weber (sigma = sum f (x) l / V), the
// mean stress rises by kn l^2 eps_v / (9 V). Exact for a regular lattice (simple cubic: kn / (3 l));
// an upper bound for a random packing, whose grains also rearrange (docs/water.md). Contacts with
// walls are not counted. length_x: the periodic length of x (the images of the neighbour list).
// Throws std::invalid_argument unless volume > 0.
double skeleton_bulk_modulus(const ParticleArrays& particles, const NeighbourList& neighbours,
                             const ContactLaw& contact, double length_x, double volume);

}  // namespace liqdem
