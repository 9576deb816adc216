#pragma once
// Particle-to-grid transfer (P2G) of velocity onto face-normal components, with the bilinear
// (tent) kernel of the face stencil: each face receives the weighted average
//   u_f = sum_p w_pf v_p[axis(f)] / sum_p w_pf,   w_pf = face_stencil(axis(f), x_p) weight of f,
// and face_weight_f = sum_p w_pf (dimensionless, about particles-per-cell in the bulk).
// Faces with zero weight get u_f = 0.
//
// APIC (Jiang, Schroeder, Selle, Teran & Stomakhin 2015, the affine P2G): when the particles
// carry affine velocities (particles.has_affine(), i.e. the transfer is apic), v_p[axis(f)] is
// replaced by the particle's affine field at the face, v_p[a] + c_a,p . (x_f - x_p), with
// c_a,p = row a of particles.affine[p]. The weights and face_weight are the same.
//
// Parallel scheme (no atomics, bitwise independent of the thread count): on the MAC grid the
// cells are cut into vertical stripes of at least 2 columns; a particle writes only faces within
// one column of its cell, so stripes of the same parity never share a face. Even stripes run in
// parallel, then odd ones; inside a stripe particles are visited in bin order. Other grids run a
// serial scatter in bin order.

#include "core/particles.h"
#include "grids/active_region.h"
#include "grids/grid.h"
#include "transfer/particle_bins.h"

namespace tide {

// With a region (grids/active_region.h; it must hold every cell within 1 cell of a particle)
// only its faces are written: the rest must already be 0 in both fields.
void particles_to_faces(const Grid& grid, const Particles& particles, const ParticleBins& bins,
                        FaceField& face_velocity, FaceField& face_weight,
                        const ActiveRegion* region = nullptr);

}  // namespace tide
