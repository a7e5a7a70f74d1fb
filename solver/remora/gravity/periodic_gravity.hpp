#pragma once
// Gravity of all particles in a periodic cube by the TreePM/P3M force split of GADGET-2
// (Springel 2005, Sec. 3.1), with a direct pair sum in place of the tree. The Newtonian
// potential is split in Fourier space with the scale r_s = 1.25 mesh spacings:
//   long range:  phi_k exp(-k^2 r_s^2), solved with FFTs on two interlaced cloud-in-cell
//                meshes (the second shifted by half a cell), whose forces are averaged;
//   short range: the rest, summed over neighbours within r_cut = 4.5 r_s, where the
//                Newtonian pair force is scaled by erfc(r/2r_s) + r/(r_s sqrt(pi))
//                exp(-r^2/4r_s^2).
// Softening (softening.hpp, spline with support h_s = 2.8 eps) is applied in the short-range
// sum, so that the total pair force is the spline-softened one even when h_s is not small
// compared with r_s; the cut-off is widened to h_s if that is larger. The k = 0 mode is zero:
// each particle also feels a uniform background of the opposite mean density.
#include "remora/core/box.hpp"
#include "remora/core/neighbours.hpp"
#include "remora/core/particles.hpp"
#include "remora/gravity/softening.hpp"

#include <array>
#include <memory>
#include <vector>

namespace remora::gravity {

class PeriodicGravity {
public:
    // Allocates the mesh, the FFTW plans and the Green's function once. Throws
    // std::invalid_argument unless the box is a periodic cube, mesh_cells >= 2, softening > 0
    // and the short-range cut-off is at most half the box (a fine enough mesh). FFTW's planner
    // is not thread-safe: construct solvers from one thread at a time.
    PeriodicGravity(const Box& box, int mesh_cells, double gravitational_constant,
                    double softening);
    ~PeriodicGravity();
    PeriodicGravity(PeriodicGravity&&) noexcept;
    PeriodicGravity& operator=(PeriodicGravity&&) noexcept;

    // Adds every particle's gravitational acceleration into the acceleration fields, which the
    // caller has enabled. Reads positions (in or near [0, L)) and masses.
    void add_accelerations(Particles& particles);

private:
    class Mesh;
    void add_short_range(Particles& particles);
    double short_range_factor(double r) const;

    Box box_;
    double gravitational_constant_;
    double split_scale_;
    double cutoff_;
    SplineSoftening softening_;
    double table_step_ = 0.0;
    std::vector<double> long_range_table_;        // (1 - S(r)) / r^3 at r = k table_step_
    std::array<std::unique_ptr<Mesh>, 2> meshes_; // interlaced
    CellGrid grid_;
};

} // namespace remora::gravity
