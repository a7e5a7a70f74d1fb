"""The study's computations on measured runs, shared by figures.py and the report, so that a
figure and the report's numbers come from one computation: statistics and fits (power
laws, the Eq. 10 fiducial drag) and maps of snapshots (column densities, slices,
the clump's frame). Units: Mpc, Msun, km/s, Gyr, dyne, as the solver's result records.
"""
import math
from dataclasses import dataclass

import numpy as np


def mean_and_scatter(values):
    """The mean and the sample standard deviation (NaN for fewer than two values)."""
    scatter = float(np.std(values, ddof=1)) if len(values) > 1 else math.nan
    return float(np.mean(values)), scatter


def power_law_exponent(x, y):
    """k in y ∝ x^k by least squares in log space, with its standard error (NaN for two
    points)."""
    log_x, log_y = np.log(np.asarray(x, dtype=float)), np.log(np.asarray(y, dtype=float))
    slope, intercept = np.polyfit(log_x, log_y, 1)
    residuals = log_y - (slope * log_x + intercept)
    dof = len(log_x) - 2
    error = (math.sqrt(np.sum(residuals ** 2) / dof / np.sum((log_x - log_x.mean()) ** 2))
             if dof > 0 else math.nan)
    return float(slope), error


def fiducial_force(points):
    """Eq. 10 for R = 2 h_ij: F = pi rho (2 h_ij)^2 (M c_s)^2. pi rho c_s^2 is each run's own
    F / (R_eff M)^2, identical within a medium; h_ij is the medium's mean."""
    scale = np.mean([p.force / (p.r_eff * p.mach) ** 2 for p in points])
    h_ij = np.mean([p.h_ij for p in points])
    return lambda mach: scale * (2.0 * h_ij * np.asarray(mach)) ** 2, h_ij


@dataclass
class PowerLaw:
    amplitude: float
    amplitude_error: float
    exponent: float
    exponent_error: float
    reduced_chi2: float
    points: int


def power_law_fit(mach, ratio, ratio_error):
    """R_eff / h_ij = A M^b by weighted least squares in log space. The errors are the
    covariance's, scaled up by the reduced chi^2 when it exceeds 1 (scatter beyond the force
    errors)."""
    x = np.log(np.asarray(mach))
    y = np.log(np.asarray(ratio))
    sigma = np.asarray(ratio_error) / np.asarray(ratio)
    sigma = np.where(sigma > 0, sigma, np.min(sigma[sigma > 0]) if np.any(sigma > 0) else 1.0)
    design = np.vstack([np.ones_like(x), x]).T
    weights = 1.0 / sigma ** 2
    normal = design.T @ (design * weights[:, None])
    covariance = np.linalg.inv(normal)
    coefficients = covariance @ (design.T @ (weights * y))
    residuals = y - design @ coefficients
    dof = max(len(x) - 2, 1)
    reduced_chi2 = float(np.sum(weights * residuals ** 2) / dof)
    covariance = covariance * max(reduced_chi2, 1.0)
    amplitude = math.exp(coefficients[0])
    return PowerLaw(amplitude, amplitude * math.sqrt(covariance[0, 0]), float(coefficients[1]),
                    math.sqrt(covariance[1, 1]), reduced_chi2, len(x))



SOLAR_MASS_G = 1.98847e33
MPC_CM = 3.0856775814913673e24
KM_CM = 1e5


def snapshot_units(snapshot):
    """The snapshot's length, mass and velocity units in Mpc, Msun and km/s, from its Units
    group: remora wrote astro snapshots in Mpc, 1e10 Msun and km/s, and writes them in GADGET's
    kpc, 1e10 Msun and km/s."""
    units = snapshot["Units"].attrs
    length, mass, time = (float(units[f"Unit {quantity} in cgs (U_{symbol})"][()])
                          for quantity, symbol in (("length", "L"), ("mass", "M"), ("time", "t")))
    return length / MPC_CM, mass / SOLAR_MASS_G, length / time / KM_CM


def cubic_spline(q):
    """The M4 kernel times h^3 (brief, 'The SPH scheme')."""
    return np.where(q < 1, 1 - 1.5 * q ** 2 + 0.75 * q ** 3,
                    np.where(q < 2, 0.25 * (2 - q) ** 3, 0.0)) / math.pi


def projected_kernel_table(samples=400):
    """The M4 cubic spline integrated along the line of sight, as a function of the projected
    q = s / h, in units of 1 / h^2 (brief, 'The SPH scheme')."""
    q = np.linspace(0.0, 2.0, samples)
    z = np.linspace(0.0, 2.0, 2001)
    values = np.array([2.0 * np.trapz(cubic_spline(np.sqrt(qi ** 2 + z ** 2)), z) for qi in q])
    return q, values


def column_density(snapshot_file, h_ij, half_width=0.35, pixels=281):
    """The clump particles (Phase 1) smoothed with h_ij and projected along the motion (x) onto
    the y-z plane about their centre of mass: (grid axis, column density in Msun / Mpc^2)."""
    import h5py
    with h5py.File(snapshot_file) as snapshot:
        length, mass, _ = snapshot_units(snapshot)
        gas = snapshot["PartType0"]
        clump = gas["Phase"][:] == 1.0
        positions = gas["Coordinates"][:][clump] * length
        masses = gas["Masses"][:][clump] * mass
        box = np.atleast_1d(snapshot["Header"].attrs["BoxSize"]) * length
    box = np.resize(box, 3)
    offsets = positions - positions[0]
    offsets -= box * np.round(offsets / box)
    centre = np.average(offsets, axis=0, weights=masses)
    relative = offsets - centre
    axis = np.linspace(-half_width, half_width, pixels)
    y, z = np.meshgrid(axis, axis, indexing="ij")
    q_table, w_table = projected_kernel_table()
    sigma = np.zeros_like(y)
    for (_, py, pz), mass in zip(relative, masses):
        q = np.hypot(y - py, z - pz) / h_ij
        sigma += mass * np.interp(q, q_table, w_table, right=0.0) / h_ij ** 2
    return axis, sigma



def cross_sections(pair, snapshot_index):
    """Areas (Mpc^2) where each clump's column density exceeds 10% of the compact clump's
    peak, each smoothed with its own run's h_ij, with the maps."""
    maps = {}
    for name, run in (("compact", pair.compact), ("diffuse", pair.diffuse)):
        maps[name] = column_density(run.snapshot(snapshot_index), run.drag["h_ij"])
    axis = maps["compact"][0]
    pixel_area = (axis[1] - axis[0]) ** 2
    threshold = 0.1 * maps["compact"][1].max()
    areas = {name: float(np.sum(sigma > threshold) * pixel_area)
             for name, (_, sigma) in maps.items()}
    return areas, maps, threshold




def rebinned(radial, factor):
    """radial.csv's shells merged factor at a time: 1 + xi is a count over the uniform
    expectation, which grows as the shell volume, so the merged value is the volume-weighted
    mean."""
    count = len(radial["radius_mpc"]) // factor * factor
    radius = radial["radius_mpc"][:count].reshape(-1, factor)
    volume = radius ** 2
    correlation = radial["correlation"][:count].reshape(-1, factor)
    return radius.mean(axis=1), (correlation * volume).sum(axis=1) / volume.sum(axis=1)


def clump_frame(snapshot_file):
    """Every particle in the clump's frame: offsets from its centre of mass (minimum image),
    velocities relative to its mean velocity, and the snapshot's gas fields, in Mpc, Msun and
    km/s."""
    import h5py
    with h5py.File(snapshot_file) as snapshot:
        length, mass, velocity = snapshot_units(snapshot)
        gas = snapshot["PartType0"]
        scales = {"Coordinates": length, "Velocities": velocity, "Masses": mass,
                  "Density": mass / length ** 3, "SmoothingLength": length}
        data = {name: gas[name][:] * scales.get(name, 1) for name in
                ("Phase", "Coordinates", "Velocities", "Masses", "Density", "SmoothingLength",
                 "TemperatureChange")}
        box = np.resize(np.atleast_1d(snapshot["Header"].attrs["BoxSize"]), 3) * length
    clump = data["Phase"] == 1.0
    offsets = data["Coordinates"] - data["Coordinates"][clump][0]
    offsets -= box * np.round(offsets / box)
    masses = data["Masses"]
    data["offset"] = offsets - np.average(offsets[clump], axis=0, weights=masses[clump])
    data["relative_velocity"] = data["Velocities"] - np.average(data["Velocities"][clump],
                                                                axis=0, weights=masses[clump])
    data["clump"] = clump
    data["h_hot"] = float(np.mean(data["SmoothingLength"][~clump]))
    data["h_clump"] = float(np.mean(data["SmoothingLength"][clump]))
    return data


def slice_map(data, values, x_range, y_range, pixels_per_mpc=100):
    """An SPH slice through the clump's centre (z = 0) of a hot-gas quantity, normalised by the
    kernel sum (Shepard), so that the clump's cavity does not read as zero:
    (x axis, y axis, map[x, y]; NaN where no hot particle reaches)."""
    x_axis = np.arange(x_range[0], x_range[1], 1.0 / pixels_per_mpc)
    y_axis = np.arange(y_range[0], y_range[1], 1.0 / pixels_per_mpc)
    grid_x, grid_y = np.meshgrid(x_axis, y_axis, indexing="ij")
    weighted = np.zeros_like(grid_x)
    weights = np.zeros_like(grid_x)
    hot = ~data["clump"]
    offsets, h = data["offset"][hot], data["SmoothingLength"][hot]
    volumes = data["Masses"][hot] / data["Density"][hot]
    near = np.abs(offsets[:, 2]) < 2 * h
    for (px, py, pz), hj, volume, value in zip(offsets[near], h[near], volumes[near],
                                               values[hot][near]):
        r = np.sqrt((grid_x - px) ** 2 + (grid_y - py) ** 2 + pz ** 2)
        w = volume * cubic_spline(r / hj) / hj ** 3
        weighted += w * value
        weights += w
    with np.errstate(invalid="ignore", divide="ignore"):
        return x_axis, y_axis, np.where(weights > 0, weighted / weights, np.nan)
