#pragma once
#include <vector>

#include "core/geometry/ParticleArrays.hpp"

namespace liqdem {

// Where the spring stiffnesses come from.
//  - Direct: kn and ks given per contact [N/m].
//  - WaveTheory: one-dimensional wave propagation. A chain of spheres of radius r (spacing 2r,
//    mass m = 4/3 pi rho r^3) carries long waves at c = 2r sqrt(k/m). Setting c to the bar
//    wave speed sqrt(E/rho) gives kn = (pi/3) E r; setting it to the shear wave speed sqrt(G/rho),
//    G = E / (2 (1 + nu)), gives ks = (pi/3) G r. See docs/contact.md.
enum class StiffnessSource { Direct, WaveTheory };

struct ContactParameters {
  StiffnessSource source = StiffnessSource::WaveTheory;
  double normal_stiffness = 0;  // Direct: kn [N/m]
  double shear_stiffness = 0;   // Direct: ks [N/m]
  double young_modulus = 0;     // WaveTheory: E [Pa]
  double poisson_ratio = 0;     // WaveTheory: nu
  double damping_ratio = 0;     // zeta, fraction of critical, for both the normal and shear dashpot
  double friction = 0.5;        // Coulomb coefficient between particles
  double wall_friction = 0.5;   // Coulomb coefficient against walls

  // Throws std::invalid_argument naming the parameter when a value is out of its range.
  void check() const;

  double shear_to_normal_ratio() const;

  // Damping ratio whose linear spring-dashpot contact, with no tension, rebounds at restitution e.
  static double damping_ratio_for_restitution(double restitution);
};

// Closed-form binary impact of the no-tension linear spring-dashpot (m x'' + c x' + k x = 0 while
// k x + c x' > 0): contact ends when the total normal force first returns to zero.
struct ImpactSolution {
  double restitution;    // rebound / approach normal speed
  double duration_omega; // contact duration times the undamped frequency sqrt(k / m_eff)
};
ImpactSolution spring_dashpot_impact(double damping_ratio);

// Cundall's contact law with per-particle "half-link" stiffness: a contact is two half-links in
// series, kn_ij = s_i s_j / (s_i + s_j), so equal spheres get kn and a wall (an identical mirror
// particle) gets s_i / 2 as well. The shear stiffness is a fixed ratio of the normal one.
class ContactLaw {
 public:
  explicit ContactLaw(const ContactParameters& p);

  // Caches each particle's half-link stiffness; call when particles are added or replaced.
  void prepare(const ParticleArrays& particles);

  const ContactParameters& parameters() const { return params_; }
  double normal_stiffness(std::size_t i, std::size_t j) const {
    return half_link_[i] * half_link_[j] / (half_link_[i] + half_link_[j]);
  }
  double wall_normal_stiffness(std::size_t i) const { return 0.5 * half_link_[i]; }
  double shear_ratio() const { return shear_ratio_; }
  // Dashpot coefficient sqrt-factor: c = 2 zeta sqrt(m_eff k).
  double damping_ratio() const { return params_.damping_ratio; }
  const std::vector<double>& half_link_stiffness() const { return half_link_; }

  // Largest contact stiffness any pair or wall contact can reach with these particles.
  double max_normal_stiffness() const;

 private:
  ContactParameters params_;
  double shear_ratio_;
  std::vector<double> half_link_;
};

}  // namespace liqdem
