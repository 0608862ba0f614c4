"""Run pyBModes on the vendored reference decks and write the frequencies as JSON.

Called by run.sh inside its venv. The decks are exactly the files under
studies/turbines/ (paths relative to the repository root, the working directory).
Every blade is clamped at its root (pyBModes' hub_conn = 1). For each blade and rotor
speed we store the first six frequencies [Hz] in pyBModes' own order with its mode
labels (participation-based, from campbell_sweep), plus pyBModes' wall time for one
modal analysis and for one Campbell sweep. The configuration of each run is recorded
next to its numbers.
"""

import argparse
import json
import os
import platform
import statistics
import sys
import time
import warnings
from importlib import metadata

import numpy as np

warnings.simplefilter("ignore")  # pyBModes warns on elastodyn_compatible=False by design

from pybmodes.campbell import campbell_sweep  # noqa: E402
from pybmodes.models import RotatingBlade  # noqa: E402

N_MODES = 6
REPEATS_RUN = 7
REPEATS_SWEEP = 5
SWEEP_STEPS = 5


def median_time(fn, repeats):
    """Median and minimum wall time [s] of `repeats` calls of fn (after one warm-up
    call); the machine is shared, so the minimum is the better estimate of the cost."""
    fn()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), min(times), times


def spectrum(blade, rpm):
    """First N_MODES frequencies [Hz] and labels at one speed, pyBModes' native order."""
    c = campbell_sweep(blade, np.array([rpm]), n_blade_modes=N_MODES, track_by_mac=False)
    f = [float(x) for x in c.frequencies[0, :N_MODES]]
    return f, list(c.labels[:N_MODES])


def case(name, build, build_desc, config, rated_rpm, deck):
    blade = build()
    speeds = {}
    for rpm in (0.0, rated_rpm):
        f, labels = spectrum(blade, rpm)
        speeds[f"{rpm:g}"] = {"rotor_speed_rpm": rpm, "frequencies_hz": f, "labels": labels}
    t_build, _, _ = median_time(build, REPEATS_RUN)
    t_run, t_run_min, runs = median_time(lambda: blade.run(n_modes=N_MODES), REPEATS_RUN)
    omega = np.linspace(0.0, rated_rpm, SWEEP_STEPS)
    t_sweep, t_sweep_min, sweeps = median_time(
        lambda: campbell_sweep(blade, omega, n_blade_modes=N_MODES), REPEATS_SWEEP
    )
    print(f"{name}: {speeds}", file=sys.stderr)
    return {
        "deck": deck,
        "constructor": build_desc,
        "configuration": config,
        "speeds": speeds,
        "timing": {
            "model_build_s": t_build,
            "modal_analysis_s": t_run,
            "modal_analysis_min_s": t_run_min,
            "modal_analysis_runs_s": runs,
            "modal_analysis_note": f"RotatingBlade.run(n_modes={N_MODES}) at the model's own speed "
            f"(median of {REPEATS_RUN} after one warm-up)",
            "campbell_sweep_s": t_sweep,
            "campbell_sweep_min_s": t_sweep_min,
            "campbell_sweep_runs_s": sweeps,
            "campbell_sweep_note": f"campbell_sweep(blade, linspace(0, {rated_rpm:g} rpm, "
            f"{SWEEP_STEPS}), n_blade_modes={N_MODES}, MAC tracking on) "
            f"(median of {REPEATS_SWEEP} after one warm-up)",
        },
    }


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", required=True)
    args = ap.parse_args()

    load_before = os.getloadavg()
    nrel_main = "studies/turbines/nrel-5mw/NRELOffshrBsline5MW_Onshore_ElastoDyn.dat"
    iea15 = "studies/turbines/iea-15-240-rwt/IEA-15-240-RWT.yaml"
    iea22 = "studies/turbines/iea-22-280-rwt/IEA-22-280-RWT.yaml"
    uniform = "studies/turbines/bmodes-uniform-blade/uniform_blade.bmi"
    elastodyn_note = (
        "from_elastodyn: element boundaries at the 49 deck stations (48 elements); "
        "AdjBlMs/AdjFlSt/AdjEdSt applied; hub radius HubRad = 1.5 m and precone "
        "PreCone(1) = -2.5 deg from the main file; GJ = 100*max(EI_flap, EI_edge), "
        "EA = 1e6*max(EI) [N], rotary inertia 1e-6*(4 m)^2*m (pyBModes' adapter "
        "proxies: ElastoDyn has no torsion, axial or rotary-inertia data)"
    )
    windio_note = (
        "from_windio(elastic='auto'): the published 6x6 elastic_properties reduced by "
        "pyBModes to the Euler-Bernoulli beam at the elastic centre / principal axes; "
        "blade clamped at r = 0 (pyBModes' windIO path sets hub radius 0 and precone 0)"
    )
    cases = {}
    cases["nrel5mw"] = case(
        "nrel5mw",
        lambda: RotatingBlade.from_elastodyn(nrel_main, elastodyn_compatible=False),
        "RotatingBlade.from_elastodyn(main, elastodyn_compatible=False)",
        {
            "elastodyn_compatible": False,
            "why": "structural twist kept (physical coupled flap/edge modes); "
            "ElastoDyn-compatible mode (twist zeroed) is stored as nrel5mw_twist_zeroed",
            "mesh": "deck stations",
            "hub_radius_m": 1.5,
            "precone_deg": -2.5,
            "note": elastodyn_note,
        },
        12.1,
        nrel_main,
    )
    cases["nrel5mw_twist_zeroed"] = case(
        "nrel5mw_twist_zeroed",
        lambda: RotatingBlade.from_elastodyn(nrel_main, elastodyn_compatible=True),
        "RotatingBlade.from_elastodyn(main, elastodyn_compatible=True)",
        {
            "elastodyn_compatible": True,
            "why": "pyBModes' default: twist and offsets zeroed (ElastoDyn's polynomial basis)",
            "mesh": "deck stations",
            "hub_radius_m": 1.5,
            "precone_deg": -2.5,
            "note": elastodyn_note,
        },
        12.1,
        nrel_main,
    )
    cases["nrel5mw_mesh200"] = case(
        "nrel5mw_mesh200",
        lambda: RotatingBlade.from_elastodyn(nrel_main, elastodyn_compatible=False, n_nodes=200),
        "RotatingBlade.from_elastodyn(main, elastodyn_compatible=False, n_nodes=200)",
        {
            "elastodyn_compatible": False,
            "why": "mesh-sensitivity check of the nrel5mw case (200 evenly spaced nodes; "
            "pyBModes re-samples the tabulated properties onto them)",
            "mesh": "200 nodes, uniform",
            "hub_radius_m": 1.5,
            "precone_deg": -2.5,
            "note": elastodyn_note,
        },
        12.1,
        nrel_main,
    )
    for key, path, rated, n_span in (
        ("iea15", iea15, 7.56, 60),
        ("iea22", iea22, 7.061131867192266, 60),
    ):
        cases[key] = case(
            key,
            lambda path=path, rated=rated, n_span=n_span: RotatingBlade.from_windio(
                path, n_span=n_span, rot_rpm=rated, elastic="auto"
            ),
            f"RotatingBlade.from_windio(yaml, n_span={n_span}, rot_rpm={rated:g}, elastic='auto')",
            {
                "n_span": n_span,
                "elastic": "auto",
                "mesh": f"{n_span} span stations (pyBModes default 30; 60 chosen for convergence)",
                "hub_radius_m": 0.0,
                "precone_deg": 0.0,
                "note": windio_note,
            },
            rated,
            path,
        )
    # Diagnostic, not a configuration of pyBModes' API: pyBModes' windIO path files the
    # stiffness about the section's out-of-plane axis (windIO K44, the edgewise one in
    # the vendored data) as flp_stff. Swapping flp/edge stiffness and rotary inertia in
    # the model it built (its section-property object, a private attribute) shows what
    # that costs: nothing at 0 rpm, the centrifugal stiffening of the wrong direction at
    # rated speed.
    def swapped(path, rated, n_span):
        b = RotatingBlade.from_windio(path, n_span=n_span, rot_rpm=rated, elastic="auto")
        sp = b._sp
        sp.flp_stff, sp.edge_stff = sp.edge_stff.copy(), sp.flp_stff.copy()
        sp.flp_iner, sp.edge_iner = sp.edge_iner.copy(), sp.flp_iner.copy()
        return b

    for key, path, rated in (("iea15", iea15, 7.56), ("iea22", iea22, 7.061131867192266)):
        cases[f"{key}_diagnostic_flap_edge_swapped"] = case(
            f"{key}_diagnostic_flap_edge_swapped",
            lambda path=path, rated=rated: swapped(path, rated, 60),
            "from_windio(...) then flp_stff <-> edge_stff and flp_iner <-> edge_iner",
            {
                "diagnostic": True,
                "why": "pyBModes reads windIO K44 (about the out-of-plane axis, the edgewise "
                "stiffness in these files) as flap; this case swaps them back",
                "n_span": 60,
                "hub_radius_m": 0.0,
                "precone_deg": 0.0,
                "note": windio_note,
            },
            rated,
            path,
        )
    cases["bmodes_uniform"] = case(
        "bmodes_uniform",
        lambda: RotatingBlade(uniform),
        "RotatingBlade(bmi)",
        {"mesh": "20 elements from the .bmi el_loc", "hub_radius_m": 0.0, "precone_deg": 0.0},
        0.0,
        uniform,
    )

    out = {
        "tool": "pyBModes",
        "pybmodes_version": metadata.version("pybmodes"),
        "numpy_version": metadata.version("numpy"),
        "scipy_version": metadata.version("scipy"),
        "python_version": platform.python_version(),
        "machine": f"{platform.machine()}, {platform.system()}",
        "n_modes": N_MODES,
        "load_average_1_5_15min_before": list(load_before),
        "load_average_1_5_15min_after": list(os.getloadavg()),
        "cpu_count": os.cpu_count(),
        "boundary_condition": "clamped root (hub_conn = 1)",
        "cases": cases,
    }
    with open(args.out, "w") as fh:
        json.dump(out, fh, indent=1)
        fh.write("\n")


if __name__ == "__main__":
    main()
