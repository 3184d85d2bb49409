"""``tire2d modes``: in-plane natural frequencies of the free inflated tire per wavenumber,
with a load those of the tire on the ground (the FE linearized about its static state), and
with a speed the rolling ring's forward and backward waves (docs/dynamics.md)."""

from __future__ import annotations

import argparse
import csv
import json
import math
import sys

from ..dynamics.mass import mass_preset
from ..errors import InputError, UsageError
from ..fe.membrane import DEFAULT_SIDEWALLS, L_REFERENCE, W_REFERENCE
from ..fe.mesh import DEFAULT_ELEMENTS
from ..model.params import RHO_A_SPEC, RHO_I_SPEC, THETA_L_MAX_DEG
from .options import add_param_options, params_from_args
from .output import json_default

__all__ = ["register"]

_TANGENTS = ("mean", "tension", "compression", "membrane")


def register(commands: argparse._SubParsersAction) -> None:
    """Add ``modes`` to the ``tire2d`` parser."""
    p = commands.add_parser(
        "modes",
        help="in-plane natural frequencies: free inflated tire, loaded tire, rolling ring",
        description="Free inflated tire: the closed-form frequencies of every branch "
        "(flexural, extensional, shear) per wavenumber n. With --deflection-mm, --load-kN or "
        "--theta-L-deg also the loaded tire's modes (the FE's tangent at its static contact "
        "state, patch held on the ground). With --speed-kmh also the rolling free ring's "
        "ground-frame forward and backward waves. Units SI in --json and --csv.",
    )
    add_param_options(p)
    p.add_argument(
        "--rho-A",
        type=float,
        metavar="KG_PER_M",
        help=f"{RHO_A_SPEC.description} [{RHO_A_SPEC.unit}], {RHO_A_SPEC.range_text()} "
        "(default: the preset's, docs/dynamics.md)",
    )
    p.add_argument(
        "--rho-I",
        type=float,
        metavar="KG_M",
        help=f"{RHO_I_SPEC.description} [{RHO_I_SPEC.unit}], {RHO_I_SPEC.range_text()} "
        "(default: the preset's)",
    )
    p.add_argument(
        "--n-max", type=int, default=10, metavar="N", help="largest wavenumber (default 10)"
    )
    p.add_argument(
        "--sidewall-tangent",
        choices=_TANGENTS,
        default="mean",
        help="free modes: linearization of the sidewall's kink at the inflated radius "
        "(default mean of K_rT and K_rC; membrane: the thesis 2.1 membrane's tangent, with "
        f"the reference L = {L_REFERENCE * 1e3:g} mm, W = {W_REFERENCE * 1e3:g} mm and "
        f"{DEFAULT_SIDEWALLS} sidewalls; the loaded modes then use the membrane too)",
    )
    given = p.add_mutually_exclusive_group()
    given.add_argument(
        "--deflection-mm",
        type=float,
        metavar="D",
        help="loaded modes at the FE's ground displacement D from the inflated tire [mm]",
    )
    given.add_argument(
        "--load-kN",
        type=float,
        metavar="F",
        help="loaded modes at the FE state carrying the vertical load F [kN]",
    )
    given.add_argument(
        "--theta-L-deg",
        type=float,
        metavar="T",
        help=f"loaded modes at the analytical model's deflection for θ_L [deg], 0 < T ≤ "
        f"{THETA_L_MAX_DEG:g} (as the dashboard's FE check)",
    )
    p.add_argument(
        "--slip",
        action="store_true",
        help="loaded modes: the patch slides freely along the ground (default: it sticks)",
    )
    p.add_argument(
        "--modes", type=int, default=20, metavar="K", help="loaded modes listed (default 20)"
    )
    p.add_argument(
        "--elements",
        type=int,
        default=DEFAULT_ELEMENTS,
        metavar="N",
        help=f"loaded modes: FE elements on the half ring (default {DEFAULT_ELEMENTS})",
    )
    p.add_argument(
        "--speed-kmh",
        type=float,
        metavar="V",
        help="rolling free ring at V [km/h]: ground-frame forward and backward waves",
    )
    p.add_argument(
        "--hoop-share",
        type=float,
        default=1.0,
        metavar="S",
        help="rolling: share of the centrifugal hoop force the belt carries, 0…1 (default 1; "
        "0: the sidewall carries it, the classical standing-wave assumption)",
    )
    out = p.add_mutually_exclusive_group()
    out.add_argument("--json", action="store_true", help="print one JSON object (SI units)")
    out.add_argument("--csv", action="store_true", help="print one CSV table (SI units)")
    p.set_defaults(run=run)


def _mass(args: argparse.Namespace) -> tuple[float, float]:
    from ..dynamics.mass import BeltMass

    default = mass_preset(args.preset)
    rho_A = default.rho_A if args.rho_A is None else args.rho_A
    rho_I = default.rho_I if args.rho_I is None else args.rho_I
    try:
        BeltMass(rho_A, rho_I)
    except InputError as e:
        flag = "--rho-A" if str(e).startswith("rho_A") else "--rho-I"
        raise UsageError(f"{flag}: {e}") from None
    return rho_A, rho_I


def _loaded_kwargs(args: argparse.Namespace, params) -> dict[str, object] | None:
    if args.deflection_mm is not None:
        from .fe import deflection_m

        return {"deflection": deflection_m(params, args.deflection_mm)}
    if args.load_kN is not None:
        if not math.isfinite(args.load_kN) or args.load_kN <= 0.0:
            raise UsageError(f"--load-kN = {args.load_kN:g} is out of range; allowed F > 0 kN")
        return {"load": args.load_kN * 1e3}
    if args.theta_L_deg is not None:
        t = args.theta_L_deg
        if not math.isfinite(t) or not 0.0 < t <= THETA_L_MAX_DEG:
            raise UsageError(
                f"--theta-L-deg = {t:g} is out of range; allowed range (0, {THETA_L_MAX_DEG:g}]"
            )
        return {"theta_L_deg": t}
    return None


def run(args: argparse.Namespace) -> int:
    from ..dynamics.ring import free_modes  # here: keeps the parser's start light

    params = params_from_args(args)
    rho_A, rho_I = _mass(args)
    if args.n_max < 0 or args.n_max > 200:
        raise UsageError(f"--n-max = {args.n_max} is out of range; allowed 0…200")
    sw = {"sidewall": args.sidewall_tangent}
    free = free_modes(params, rho_A, rho_I, n_max=args.n_max, **sw)
    loaded = None
    given = _loaded_kwargs(args, params)
    if given is not None:
        from ..dynamics.loaded import loaded_modes  # the FE: scipy

        if not 1 <= args.modes <= 200:
            raise UsageError(f"--modes = {args.modes} is out of range; allowed 1…200")
        if not 16 <= args.elements <= 20_000:
            raise UsageError(f"--elements = {args.elements} is out of range; allowed 16…20000")
        loaded = loaded_modes(
            params,
            rho_A,
            rho_I,
            **given,
            slip=args.slip,
            n_modes=args.modes,
            n_elements=args.elements,
            **sw,
        )
    rolling = None
    if args.speed_kmh is not None:
        from ..dynamics.rolling import campbell

        v = args.speed_kmh
        if not math.isfinite(v) or not 0.0 <= v <= 1000.0:
            raise UsageError(f"--speed-kmh = {v:g} is out of range; allowed range [0, 1000]")
        if not 0.0 <= args.hoop_share <= 1.0:
            raise UsageError(
                f"--hoop-share = {args.hoop_share:g} is out of range; allowed range [0, 1]"
            )
        rolling = campbell(
            params,
            rho_A,
            rho_I,
            n_max=args.n_max,
            speeds_kmh=[v],
            hoop_share=args.hoop_share,
            **sw,
        )
        if rolling.unstable_speed is not None:
            raise InputError(
                f"--speed-kmh = {v:g}: the spinning ring is unstable at this speed with "
                f"--hoop-share {args.hoop_share:g} (the centrifugal softening exceeds its "
                "stiffness); no natural frequencies"
            )
    if args.json:
        _print_json(params, rho_A, rho_I, free, loaded, rolling)
    elif args.csv:
        _print_csv(free, loaded, rolling)
    else:
        _print_text(free, loaded, rolling)
    return 0


def _rolling_rows(rolling) -> list[dict[str, object]]:
    from ..dynamics.ring import BRANCHES

    return [
        {
            "n": int(n),
            "branch": list(BRANCHES),
            "forward_Hz": [float(f) for f in rolling.forward[0, k]],
            "backward_Hz": [float(f) for f in rolling.backward[0, k]],
        }
        for k, n in enumerate(rolling.n)
    ]


def _print_json(params, rho_A, rho_I, free, loaded, rolling) -> None:
    fnd = free.foundation
    out: dict[str, object] = {
        "params": params.to_dict(),
        "rho_A": rho_A,
        "rho_I": rho_I,
        "sidewall_tangent": fnd.law,
        "K_r_Pa": fnd.K_r,
        "K_theta_Pa": fnd.K_theta,
        "inflated_radius_m": fnd.radius,
        "hoop_force_N": fnd.hoop_force,
        "free": free.rows(),
    }
    if loaded is not None:
        out["loaded"] = loaded.rows()
        out["loaded_state"] = {
            "deflection_m": loaded.deflection,
            "load_N": loaded.load,
            "contact_length_m": loaded.contact_length,
            "contact_nodes": loaded.contact_nodes,
            "slip": loaded.slip,
            "n_elements": loaded.n_elements,
            "sidewall": loaded.sidewall,
            "vertical_stiffness_N_per_m": loaded.vertical_stiffness,
        }
    if rolling is not None:
        out["rolling"] = {
            "speed_m_per_s": float(rolling.speed[0]),
            "hoop_share": rolling.hoop_share,
            "modes": _rolling_rows(rolling),
        }
    print(json.dumps(out, default=json_default, allow_nan=False))


def _print_csv(free, loaded, rolling) -> None:
    w = csv.writer(sys.stdout, lineterminator="\n")
    w.writerow(["case", "n", "branch", "symmetry", "f_Hz"])
    for row in free.rows():
        for f, b in zip(row["f_Hz"], row["branch"], strict=True):
            w.writerow(["free", row["n"], b, "", f"{f:.10g}"])
    if loaded is not None:
        for row in loaded.rows():
            w.writerow(["loaded", "", "", row["symmetry"], f"{row['f_Hz']:.10g}"])
    if rolling is not None:
        for row in _rolling_rows(rolling):
            for key in ("forward", "backward"):
                for f, b in zip(row[f"{key}_Hz"], row["branch"], strict=True):
                    w.writerow([key, row["n"], b, "", f"{f:.10g}"])


def _print_text(free, loaded, rolling) -> None:
    print(f"free inflated tire ({free.foundation.text()}), frequencies in Hz:")
    print(f"{'n':>3}  {'flexural':>10}  {'extensional':>11}  {'shear':>10}")
    for n in free.n:
        fl, ex, sh = (free.frequency(int(n), b) for b in ("flexural", "extensional", "shear"))
        print(f"{int(n):>3}  {fl:>10.2f}  {ex:>11.2f}  {sh:>10.2f}")
    if loaded is not None:
        how = "sliding" if loaded.slip else "stuck"
        print(
            f"\nloaded tire (FE, {loaded.n_elements} elements): D = "
            f"{loaded.deflection * 1e3:.3f} mm, F = {loaded.load * 1e-3:.4f} kN, patch "
            f"{loaded.contact_length * 1e3:.1f} mm {how}, dF/dD = "
            f"{loaded.vertical_stiffness * 1e-3:.2f} N/mm; frequencies in Hz:"
        )
        for i, row in enumerate(loaded.rows()):
            print(f"{i + 1:>3}  {row['f_Hz']:>10.2f}  {row['symmetry']}")
    if rolling is not None:
        v = float(rolling.speed[0]) * 3.6
        print(
            f"\nrolling free ring at {v:g} km/h (hoop share {rolling.hoop_share:g}: the belt's "
            "part of the centrifugal hoop force), ground-frame Hz (backward < 0: past its "
            "standing-wave speed):"
        )
        print(f"{'n':>3}  {'flexural fwd':>12}  {'bwd':>9}  {'extensional fwd':>15}  {'bwd':>9}")
        for row in _rolling_rows(rolling):
            fw, bw = row["forward_Hz"], row["backward_Hz"]
            print(f"{row['n']:>3}  {fw[0]:>12.2f}  {bw[0]:>9.2f}  {fw[1]:>15.2f}  {bw[1]:>9.2f}")
