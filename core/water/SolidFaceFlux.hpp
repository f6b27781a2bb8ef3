#pragma once
// Solid volume flux through the faces of a CellGrid: each sphere's section on a face (exact
// disc-square intersection, closed form) times its velocity normal to the face. The water the
// skeleton carries across a face is proportional to it (PoreWaterGrid, WaterTransport::WithSkeleton).
#include <vector>

#include "core/geometry/ParticleArrays.hpp"
#include "core/water/CellGrid.hpp"

namespace liqdem {

// Area of the disc of radius rho centred at the origin inside {u >= a, v >= b}; any argument may
// be infinite, one <= -rho does not cut.
double disc_quadrant_area(double rho, double a, double b);

namespace detail {
// The same for 0 <= a, b (a corner of the disc; 0 where nothing of it lies beyond both lines).
double disc_corner_area(double rho, double a, double b);
}  // namespace detail

// Calls section(axis, cell, area) for every face square the sphere's section crosses: the face
// lies on the low side of `cell` along `axis` (flat index; for the grid's high boundary plane,
// `cell` is the last cell and high_boundary is true), area its part of the sphere's section.
template <class Section>
void for_each_face_section(const CellGrid& grid, const Vec3& centre, double r, Section&& section);

// Per face: the solid section area [m^2] and the solid volume flux [m^3/s] along +axis, for each
// cell's low face (to its - neighbour, or the grid's low boundary) and, for the last cells along
// an axis, the grid's high boundary.
struct SolidFaceFlux {
  std::vector<Vec3> low_area, low_flux;
  std::vector<Vec3> high_boundary_area, high_boundary_flux;
};

// Sections are taken at the mid-step positions x - v dt / 2 (positions are at the end of the
// step, velocities at its middle), so area x velocity x dt is the volume swept to second order.
// Shared out among `threads` OpenMP threads; the same bits for any number of them.
void accumulate_solid_face_flux(const CellGrid& grid, const ParticleArrays& particles, double dt, SolidFaceFlux& flux,
                                int threads = 1);

}  // namespace liqdem

#include "core/water/SolidFaceFlux.inl"
