#include "remora/gravity/periodic_gravity.hpp"

#include "remora/gravity/gravity_arrays.hpp"

#include <fftw3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <type_traits>
#include <vector>

namespace remora::gravity {

namespace {

constexpr double split_scale_per_cell = 1.25;  // r_s / mesh spacing (Springel 2005, Sec. 3.1)
constexpr double cutoff_per_split_scale = 4.5; // r_cut / r_s (GADGET-2's RCUT)
// Intervals of the long-range table over [0, r_cut]: linear interpolation is then good to
// about 1e-7 of the long-range force, far below the mesh's own error.
constexpr std::size_t table_intervals = 4096;

double validated_side(const Box& box, int mesh_cells, double softening) {
    if (!box.periodic) throw std::invalid_argument("periodic gravity needs a periodic box");
    if (box.size[1] != box.size[0] || box.size[2] != box.size[0])
        throw std::invalid_argument("periodic gravity needs a cubic box");
    if (mesh_cells < 2) throw std::invalid_argument("the gravity mesh needs at least 2 cells");
    if (!(softening > 0.0)) throw std::invalid_argument("softening must be positive");
    return box.size[0];
}

struct FftwFree {
    void operator()(void* memory) const { fftw_free(memory); }
};
struct FftwDestroyPlan {
    void operator()(fftw_plan plan) const { fftw_destroy_plan(plan); }
};
using Plan = std::unique_ptr<std::remove_pointer_t<fftw_plan>, FftwDestroyPlan>;

} // namespace

// One particle mesh for the long range: cloud-in-cell assignment of mass to nodes at
// x = p * spacing + offset, the split Green's function in Fourier space, spectral
// differentiation and cloud-in-cell interpolation back (Hockney & Eastwood 1988, Ch. 5 and 7).
// Assignment and interpolation share one window and the gradient is odd, so the mesh forces
// of a pair are equal and opposite and a particle exerts none on itself.
class PeriodicGravity::Mesh {
public:
    Mesh(const Box& box, int cells, double gravitational_constant, double split_scale,
         double offset)
        : box_(box), offset_(offset), cells_(static_cast<std::size_t>(cells)),
          spacing_(box.size[0] / cells), real_size_(cells_ * cells_ * cells_),
          complex_size_(cells_ * cells_ * (cells_ / 2 + 1)), real_(fftw_alloc_real(real_size_)),
          potential_(fftw_alloc_complex(complex_size_)),
          gradient_(fftw_alloc_complex(complex_size_)),
          forward_(fftw_plan_dft_r2c_3d(cells, cells, cells, real_.get(), potential_.get(),
                                        FFTW_ESTIMATE)),
          backward_(fftw_plan_dft_c2r_3d(cells, cells, cells, gradient_.get(), real_.get(),
                                         FFTW_ESTIMATE)) {
        if (!real_ || !potential_ || !gradient_ || !forward_ || !backward_)
            throw std::runtime_error("cannot allocate the gravity mesh");
        set_wavenumbers();
        set_green_function(gravitational_constant, split_scale);
    }

    void assign_mass(const Particles& particles) {
        std::fill_n(real_.get(), real_size_, 0.0);
        const double* mass = particles.data(Field::mass);
        const auto positions = coordinates(particles);
        for (std::size_t i = 0; i < particles.size(); ++i)
            for_each_node(positions, i, [&](std::size_t node, double weight) {
                real_.get()[node] += weight * mass[i];
            });
    }

    void solve_potential() {
        fftw_execute(forward_.get());
        fftw_complex* potential = potential_.get();
        for (std::size_t c = 0; c < complex_size_; ++c) {
            potential[c][0] *= green_[c];
            potential[c][1] *= green_[c];
        }
    }

    // a_k = -i k_axis phi_k, transformed back and interpolated to the particles.
    void add_acceleration(int axis, Particles& particles) {
        const fftw_complex* potential = potential_.get();
        fftw_complex* gradient = gradient_.get();
        for_each_mode([&](std::size_t c, const std::array<std::size_t, 3>& index) {
            const double k = derivative_wavenumber_[index[axis]];
            gradient[c][0] = k * potential[c][1];
            gradient[c][1] = -k * potential[c][0];
        });
        fftw_execute(backward_.get());
        constexpr std::array<Field, 3> fields{Field::acceleration_x, Field::acceleration_y,
                                              Field::acceleration_z};
        double* acceleration = particles.data(fields[axis]);
        const double* mesh = real_.get();
        const auto positions = coordinates(particles);
        const auto count = static_cast<std::ptrdiff_t>(particles.size());
#pragma omp parallel for schedule(static)
        for (std::ptrdiff_t i = 0; i < count; ++i) {
            double sum = 0.0;
            for_each_node(positions, static_cast<std::size_t>(i),
                          [&](std::size_t node, double weight) { sum += weight * mesh[node]; });
            acceleration[i] += sum;
        }
    }

private:
    using Coordinates = std::array<const double*, 3>;
    static Coordinates coordinates(const Particles& particles) {
        return {particles.data(Field::position_x), particles.data(Field::position_y),
                particles.data(Field::position_z)};
    }

    // Calls visit(node, weight) for the 8 nodes of particle i's cloud.
    template <class Visit>
    void for_each_node(const Coordinates& position, std::size_t i, Visit&& visit) const {
        std::array<std::array<std::size_t, 2>, 3> node{};
        std::array<std::array<double, 2>, 3> weight{};
        for (int axis = 0; axis < 3; ++axis) {
            const double s = box_.wrap(position[axis][i] - offset_, axis) / spacing_;
            const double base = std::floor(s);
            const std::size_t low = static_cast<std::size_t>(base) % cells_;
            node[axis] = {low, (low + 1) % cells_};
            weight[axis] = {1.0 - (s - base), s - base};
        }
        for (int a = 0; a < 2; ++a)
            for (int b = 0; b < 2; ++b)
                for (int c = 0; c < 2; ++c)
                    visit((node[0][a] * cells_ + node[1][b]) * cells_ + node[2][c],
                          weight[0][a] * weight[1][b] * weight[2][c]);
    }

    // Calls visit(c, index) for every stored mode c of the real-to-complex transform, with its
    // mode index along each axis.
    template <class Visit> void for_each_mode(Visit&& visit) const {
        std::size_t c = 0;
        for (std::size_t i = 0; i < cells_; ++i)
            for (std::size_t j = 0; j < cells_; ++j)
                for (std::size_t l = 0; l <= cells_ / 2; ++l)
                    visit(c++, {i, j, l});
    }

    // Mode p along an axis has k = 2 pi p / L for p <= N/2, 2 pi (p - N) / L above. The
    // derivative drops the Nyquist mode, whose i k would not transform back to a real field.
    void set_wavenumbers() {
        const double fundamental = 2.0 * std::numbers::pi / box_.size[0];
        const auto cells = static_cast<int>(cells_);
        for (int p = 0; p < cells; ++p) {
            const double k = fundamental * (2 * p <= cells ? p : p - cells);
            wavenumber_.push_back(k);
            derivative_wavenumber_.push_back(2 * p == cells ? 0.0 : k);
        }
    }

    // G(k) = -4 pi G exp(-k^2 r_s^2) / k^2 (Springel 2005, Sec. 3.1), divided by the square of
    // the cloud-in-cell window prod_axis sinc^2(k_axis spacing / 2), once for assignment and
    // once for interpolation, and by the volume, which turns node masses into a density and
    // normalises FFTW's unscaled pair of transforms.
    void set_green_function(double gravitational_constant, double split_scale) {
        auto window = [&](double k) {
            const double argument = 0.5 * k * spacing_;
            const double sinc = argument == 0.0 ? 1.0 : std::sin(argument) / argument;
            return sinc * sinc;
        };
        green_.resize(complex_size_);
        for_each_mode([&](std::size_t c, const std::array<std::size_t, 3>& index) {
            const double kx = wavenumber_[index[0]], ky = wavenumber_[index[1]],
                         kz = wavenumber_[index[2]];
            const double k_squared = kx * kx + ky * ky + kz * kz;
            const double w = window(kx) * window(ky) * window(kz);
            green_[c] = k_squared == 0.0 ? 0.0
                                         : -4.0 * std::numbers::pi * gravitational_constant *
                                               std::exp(-k_squared * split_scale * split_scale) /
                                               (k_squared * w * w * box_.volume());
        });
    }

    Box box_;
    double offset_;
    std::size_t cells_;
    double spacing_;
    std::size_t real_size_, complex_size_;
    std::unique_ptr<double, FftwFree> real_; // node masses, then one acceleration component
    std::unique_ptr<fftw_complex, FftwFree> potential_; // phi_k
    std::unique_ptr<fftw_complex, FftwFree> gradient_;  // -i k phi_k; consumed by backward_
    Plan forward_, backward_;
    std::vector<double> wavenumber_, derivative_wavenumber_, green_;
};

PeriodicGravity::PeriodicGravity(const Box& box, int mesh_cells, double gravitational_constant,
                                 double softening)
    : box_(box), gravitational_constant_(gravitational_constant),
      split_scale_(split_scale_per_cell * validated_side(box, mesh_cells, softening) / mesh_cells),
      cutoff_(std::max(cutoff_per_split_scale * split_scale_,
                       spline_support_per_softening * softening)),
      softening_{softening} {
    if (cutoff_ > 0.5 * box.size[0])
        throw std::invalid_argument("gravity cut-off exceeds half the box: refine the mesh");
    const ForceSplit split{split_scale_};
    table_step_ = cutoff_ / table_intervals;
    // One entry past r_cut too, for a separation whose square root rounds up to r_cut.
    for (std::size_t k = 0; k <= table_intervals + 1; ++k)
        long_range_table_.push_back(split.long_range_factor(k * table_step_));
    // Interlacing (Hockney & Eastwood 1988, Ch. 7): the second mesh is shifted by half a
    // cell along each axis, which cancels the leading alias of the cloud-in-cell scheme; the
    // forces of each mesh count half.
    const double half_cell = 0.5 * box.size[0] / mesh_cells;
    for (int m = 0; m < 2; ++m)
        meshes_[m] = std::make_unique<Mesh>(box, mesh_cells, 0.5 * gravitational_constant,
                                            split_scale_, m * half_cell);
}

PeriodicGravity::~PeriodicGravity() = default;
PeriodicGravity::PeriodicGravity(PeriodicGravity&&) noexcept = default;
PeriodicGravity& PeriodicGravity::operator=(PeriodicGravity&&) noexcept = default;

void PeriodicGravity::add_accelerations(Particles& particles) {
    for (const auto& mesh : meshes_) {
        mesh->assign_mass(particles);
        mesh->solve_potential();
        for (int axis = 0; axis < 3; ++axis)
            mesh->add_acceleration(axis, particles);
    }
    add_short_range(particles);
}

// The softened pair force less the part the mesh carries, for r < r_cut: the total is the
// spline-softened force, and beyond h_s this is GADGET-2's S(r)/r^3. The long-range part is
// interpolated from a table, which spares an erf and an exp per pair.
double PeriodicGravity::short_range_factor(double r) const {
    const double position = r / table_step_;
    const auto k = static_cast<std::size_t>(position);
    const double fraction = position - static_cast<double>(k);
    const double long_range =
        (1.0 - fraction) * long_range_table_[k] + fraction * long_range_table_[k + 1];
    return softening_.force_factor(r) - long_range;
}

void PeriodicGravity::add_short_range(Particles& particles) {
    grid_.build(particles, box_, cutoff_);
    // Named pointers, not a structured binding: Clang 14 cannot capture a binding in an
    // OpenMP region (the fuzz build, make fuzz).
    const GravityArrays arrays = GravityArrays::of(particles);
    const double *x = arrays.x, *y = arrays.y, *z = arrays.z, *mass = arrays.mass;
    double *ax = arrays.ax, *ay = arrays.ay, *az = arrays.az;
    const double cutoff_squared = cutoff_ * cutoff_;
    const auto count = static_cast<std::ptrdiff_t>(particles.size());
#pragma omp parallel for schedule(dynamic, 64)
    for (std::ptrdiff_t k = 0; k < count; ++k) {
        // In cell order, so that successive queries meet the same candidates in cache.
        const std::uint32_t i = grid_.order()[static_cast<std::size_t>(k)];
        double sum_x = 0.0, sum_y = 0.0, sum_z = 0.0;
        grid_.for_each_candidate(x[i], y[i], z[i], cutoff_, [&](std::uint32_t j) {
            const double dx = box_.separation(x[i], x[j], 0);
            const double dy = box_.separation(y[i], y[j], 1);
            const double dz = box_.separation(z[i], z[j], 2);
            const double r_squared = dx * dx + dy * dy + dz * dz;
            if (j == i || r_squared >= cutoff_squared) return;
            const double weight = mass[j] * short_range_factor(std::sqrt(r_squared));
            sum_x += weight * dx;
            sum_y += weight * dy;
            sum_z += weight * dz;
        });
        ax[i] -= gravitational_constant_ * sum_x;
        ay[i] -= gravitational_constant_ * sum_y;
        az[i] -= gravitational_constant_ * sum_z;
    }
}

} // namespace remora::gravity
