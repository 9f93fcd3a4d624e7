#!/usr/bin/python3
"""Post-processing of the cylinder tutorial (thesis 5.3.2): per mesh case, the Strouhal number
from the lift signal's dominant frequency after the start-up transient and the mean drag, from
OpenFOAM's forceCoeffs output; plots with gnuplot; the velocity magnitude at the last time,
sampled with VTK (no OpenGL needed) and drawn with gnuplot; results.md.

Usage: analyse.py [-o DIR] CASE [CASE ...]    (cases named poly<N>k, layers<N>k, layersdual<N>k,
                                              prismdual<N>k or hex<N>k)
Prints one line per case:  RESULT <poly|layers|layersdual|prismdual|hex> cells=<n> St=<x> Cd=<x>
Needs Debian's python3 with numpy and python3-vtk9 (vtk only for the velocity picture)."""
import glob
import math
import os
import re
import subprocess
import sys

import numpy as np

D = 8e-3                 # cylinder diameter (m)
UINF = 2.446769e-2       # inflow velocity (m/s), Re = 195
L, H = 0.1, 0.05         # channel (m)
XC, YC = 0.025, 0.025    # cylinder centre
ST_UNCONFINED = 0.196    # Re = 195, unconfined (Williamson 1996 fit)
ST_RANGE = (0.196, 0.235)  # unconfined .. 16 % blockage upper estimate (see README.md)
KINDS = ("poly", "layers", "layersdual", "prismdual", "hex")  # mesh kinds by name prefix, in table order


def read_coefficients(case):
    """(t, Cd, Cl) from postProcessing/forceCoeffs/<start>/coefficient.dat, restarts merged."""
    rows = {}
    files = glob.glob(os.path.join(case, "postProcessing", "forceCoeffs", "*", "coefficient*.dat"))
    files += glob.glob(os.path.join(case, "postProcessing", "forceCoeffs", "*", "forceCoeffs*.dat"))
    for path in sorted(files, key=lambda p: float(os.path.basename(os.path.dirname(p)))):
        cols = None
        with open(path) as f:
            for line in f:
                if line.startswith("#"):
                    names = line[1:].split()
                    if names and names[0] == "Time":
                        cols = names
                    continue
                v = line.split()
                if cols is None or len(v) < len(cols):
                    continue
                rows[float(v[0])] = (float(v[cols.index("Cd")]), float(v[cols.index("Cl")]))
    t = np.array(sorted(rows))
    c = np.array([rows[k] for k in t]) if len(t) else np.zeros((0, 2))
    return t, c[:, 0], c[:, 1]


def upward_crossings(t, y):
    """Times where y crosses zero upwards (linear interpolation)."""
    s = np.nonzero((y[:-1] < 0) & (y[1:] >= 0))[0]
    return t[s] - y[s] * (t[s + 1] - t[s]) / (y[s + 1] - y[s])


def analyse_signal(t, cd, cl):
    """Strouhal number, mean Cd and lift amplitude over the saturated part of the lift signal:
    the cycles (upward zero crossing to upward zero crossing of Cl - mean) after the start-up
    transient, i.e. the longest run of final cycles whose amplitude is within 2 % of the last
    ones'. St from the mean period of those cycles; a spectral estimate (FFT peak, parabolic
    interpolation) over the same window as a cross-check. Without 3 such cycles St is nan and
    Cd the mean over the second half of the signal."""
    r = {"St": math.nan, "StFFT": math.nan, "Cd": math.nan, "ClAmp": math.nan, "cycles": 0,
         "window": (math.nan, math.nan), "tEnd": t[-1] if len(t) else math.nan}
    if len(t) < 4:
        return r
    half = t >= 0.5 * t[-1]
    r["Cd"] = float(np.mean(cd[half]))
    tail = t >= 0.6 * t[-1]
    x = upward_crossings(t, cl - np.mean(cl[tail]))
    if len(x) < 4:
        return r
    amps = np.array([np.max(np.abs(cl[(t >= a) & (t < b)] - np.mean(cl[tail])))
                     for a, b in zip(x[:-1], x[1:])])
    final = np.mean(amps[-3:])
    k = len(amps)
    while k > 0 and abs(amps[k - 1] - final) <= 0.02 * final:
        k -= 1
    n = len(amps) - k  # saturated cycles
    if n < 3 or final < 1e-3:
        return r
    t0, t1 = x[k], x[-1]
    w = (t >= t0) & (t <= t1)
    period = (t1 - t0) / n
    r["St"] = D / (UINF * period)
    r["Cd"] = float(np.trapz(cd[w], t[w]) / (t[w][-1] - t[w][0]))
    r["ClAmp"] = float(final)
    r["cycles"] = n
    r["window"] = (t0, t1)
    # FFT cross-check on a uniform resampling of the window, zero-padded 16x
    m = 4096
    tu = np.linspace(t0, t1, m, endpoint=False)
    yu = np.interp(tu, t, cl)
    yu -= yu.mean()
    spec = np.abs(np.fft.rfft(yu * np.hanning(m), 16 * m))
    f = np.fft.rfftfreq(16 * m, tu[1] - tu[0])
    i = int(np.argmax(spec[1:])) + 1
    if 1 <= i < len(spec) - 1:
        a, b, c = np.log(spec[i - 1:i + 2] + 1e-300)
        i = i + 0.5 * (a - c) / (a - 2 * b + c)
    r["StFFT"] = float(np.interp(i, np.arange(len(f)), f)) * D / UINF
    return r


def mesh_info(case):
    """name, kind (poly|layers|hex, from the name) and cells (from log.checkMesh)."""
    name = os.path.basename(os.path.normpath(case))
    kind = max((k for k in KINDS if name.startswith(k)), key=len, default="poly")
    cells = None
    log = os.path.join(case, "log.checkMesh")
    if os.path.exists(log):
        m = re.search(r"\n\s+cells:\s+(\d+)", open(log).read())
        cells = int(m.group(1)) if m else None
    return name, kind, cells


# ---------------------------------------------------------------- velocity field picture

def sample_velocity(case, nx=800):
    """|U|/Uinf at the last written time on a regular grid in the mid-plane of the slab,
    probing cell values (each sample takes the value of the cell it falls in, so the polyhedra
    show as they are, with no interpolation to points). Returns (time, path of the grid file)
    or None when there is no written time or VTK is missing."""
    try:
        import vtk
        from vtk.util.numpy_support import vtk_to_numpy
    except ImportError:
        return None
    times = [d for d in os.listdir(case) if re.fullmatch(r"[0-9.eE+-]+", d) and float(d) > 0
             and os.path.exists(os.path.join(case, d, "U"))]
    if not times:
        return None
    last = max(times, key=float)
    foam = os.path.join(case, "case.foam")
    open(foam, "a").close()
    reader = vtk.vtkOpenFOAMReader()
    reader.SetFileName(foam)
    reader.CreateCellToPointOff()
    reader.UpdateInformation()
    reader.UpdateTimeStep(float(last))
    reader.Update()
    blocks = reader.GetOutput()
    grid = None
    it = blocks.NewIterator()
    it.InitTraversal()
    while not it.IsDoneWithTraversal():
        grid = it.GetCurrentDataObject()
        break
    if grid is None:
        return None
    zmin, zmax = grid.GetBounds()[4:6]
    ny = int(nx * H / L)
    plane = vtk.vtkImageData()
    plane.SetDimensions(nx, ny, 1)
    plane.SetOrigin(0.5 * L / nx, 0.5 * H / ny, 0.5 * (zmin + zmax))
    plane.SetSpacing(L / nx, H / ny, 1)
    probe = vtk.vtkProbeFilter()
    probe.SetInputData(plane)
    probe.SetSourceData(grid)
    probe.Update()
    out = probe.GetOutput()
    u = vtk_to_numpy(out.GetPointData().GetArray("U"))
    valid = vtk_to_numpy(out.GetPointData().GetArray(probe.GetValidPointMaskArrayName()))
    mag = np.linalg.norm(u, axis=1) / UINF
    mag[valid == 0] = np.nan
    mag = mag.reshape(ny, nx)
    path = os.path.join(case, "velocity.dat")
    with open(path, "w") as f:
        for j in range(ny):
            y = (j + 0.5) * H / ny * 1e3
            for i in range(nx):
                x = (i + 0.5) * L / nx * 1e3
                v = mag[j, i]
                f.write("%.4g %.4g %s\n" % (x, y, "NaN" if np.isnan(v) else "%.4g" % v))
            f.write("\n")
    return last, path


# ---------------------------------------------------------------- plots

def gnuplot(script, log, width, height):
    terminal = "png size %d,%d" % (width, height)
    p = subprocess.run(["gnuplot", "-e", "set terminal"], capture_output=True, text=True)
    if "pngcairo" in p.stdout + p.stderr:
        terminal = "pngcairo size %d,%d font ',11'" % (width, height)
    with open(log, "a") as f:
        subprocess.run(["gnuplot"], input=script.replace("TERMINAL", terminal), text=True,
                       stdout=f, stderr=subprocess.STDOUT, check=False)


def plot_coefficients(cases, out, log):
    lo, hi = math.inf, -math.inf  # Cd range without the impulsive start (Cd ~ 400 at t = 0)
    for case in cases:
        t, cd, cl = read_coefficients(case)
        np.savetxt(os.path.join(case, "coefficients.dat"), np.column_stack([t, cd, cl]),
                   header="t Cd Cl", fmt="%.8g")
        late = cd[t >= t[0] + 2] if len(t) else []
        if len(late):
            lo, hi = min(lo, late.min()), max(hi, late.max())
    cdRange = "[%g:%g]" % (lo - 0.1 * (hi - lo) - 0.01, hi + 0.1 * (hi - lo) + 0.01) if lo < hi else "[*:*]"
    lines = lambda col: ", ".join("'%s/coefficients.dat' using 1:%d with lines title '%s'"
                                  % (c, col, os.path.basename(c)) for c in cases)
    gnuplot("""set terminal TERMINAL
set output '%s'
set multiplot layout 2,1 title 'Cylinder at Re = 195: force coefficients (forceCoeffs)'
set grid
set key outside right
set ylabel 'C_l'
unset xlabel
plot %s
set ylabel 'C_d'
set xlabel 't (s)'
set yrange %s
plot %s
unset multiplot
""" % (out, lines(3), cdRange, lines(2)), log, 1000, 700)


def plot_study(rows, out, log):
    """St and Cd against cell count, poly beside layers and hex."""
    dat = {}
    for kind in KINDS:
        path = os.path.join(os.path.dirname(out), ".%s.tmp" % kind)
        with open(path, "w") as f:
            for r in rows:
                if r["kind"] == kind and r["cells"]:
                    f.write("%d %s %s\n" % (r["cells"], r["St"], r["Cd"]))
        dat[kind] = path
    style = {"poly": "with linespoints pt 7 lw 2 title 'poly (polyDual)'",
             "layers": "with linespoints pt 9 ps 1.5 lw 2 title 'layers (prisms kept, core dualled)'",
             "layersdual": "with points pt 11 ps 1.5 title 'layersdual (the same, prisms dualled)'",
             "prismdual": "with points pt 13 ps 1.5 title 'prismdual (poly15k unsplit, dualled)'",
             "hex": "with points pt 5 ps 1.8 title 'hex (extruded quads)'"}
    present = [k for k in KINDS if any(r["kind"] == k and r["cells"] for r in rows)]
    series = lambda col: ", \\\n     ".join("'%s' using ($1/1000):($%d) %s" % (dat[k], col, style[k])
                                           for k in present)
    gnuplot("""set terminal TERMINAL
set output '%(out)s'
set multiplot layout 1,2 title 'Cylinder at Re = 195, 16 %% blockage: Strouhal number and mean drag against mesh size'
set grid
set xlabel 'cells'
set format x '%%.0fk'
set key below maxrows 2
set ylabel 'St = f d / U'
set object 1 rect from graph 0, first %(lo)g to graph 1, first %(hi)g fc rgb '#e8e8e8' fs solid 1.0 noborder behind
set label 1 'literature range (README)' at graph 0.03, first %(hi)g - 0.002 tc rgb 'gray40'
plot [*:*][%(lo)g - 0.01:%(hi)g + 0.01] %(st)s
unset object 1
unset label 1
set ylabel 'mean C_d'
plot %(cd)s
unset multiplot
""" % dict(out=out, st=series(2), cd=series(3), lo=ST_RANGE[0], hi=ST_RANGE[1]), log, 1100, 540)
    for p in dat.values():
        os.remove(p)


def plot_velocity(fields, out, log):
    """fields: list of (title, grid file); stacked vertically."""
    n = len(fields)
    body = ""
    for title, path in fields:
        body += """set title '%s'
plot '%s' using 1:2:3 with image notitle
""" % (title, path)
    gnuplot("""set terminal TERMINAL
set output '%s'
set multiplot layout %d,1
set size ratio -1
set xrange [0:100]
set yrange [0:50]
set xlabel 'x (mm)'
set ylabel 'y (mm)'
set cblabel '|U| / U_{in}'
set cbrange [0:1.6]
set palette defined (0 '#30123b', 0.1 '#4662d7', 0.25 '#36aaf9', 0.4 '#1ae4b6', 0.55 '#72fe5e', 0.7 '#c8ef34', 0.8 '#faba39', 0.9 '#f66b19', 1 '#ca2a04')
set object 1 circle at %g,%g size %g front fc rgb 'gray70' fs solid 1.0 border lc rgb 'black'
%s
unset multiplot
""" % (out, n, XC * 1e3, YC * 1e3, D * 500, body), log, 1000, 40 + 470 * n)


# ---------------------------------------------------------------- main

def fmt(x, f="%.4f"):
    return "nan" if x is None or (isinstance(x, float) and math.isnan(x)) else f % x


def main(argv):
    outdir = "."
    if len(argv) > 2 and argv[1] == "-o":
        outdir, argv = argv[2], [argv[0]] + argv[3:]
    cases = [c.rstrip("/") for c in argv[1:]]
    if not cases:
        sys.exit(__doc__)
    log = os.path.join(outdir, "log.gnuplot")
    open(log, "w").close()
    rows = []
    for case in cases:
        name, kind, cells = mesh_info(case)
        t, cd, cl = read_coefficients(case)
        r = analyse_signal(t, cd, cl)
        r.update(name=name, kind=kind, cells=cells, case=case)
        rows.append(r)
    rows.sort(key=lambda r: (KINDS.index(r["kind"]), r["cells"] or 0))
    results = ["RESULT %s cells=%s St=%s Cd=%s" % (r["kind"], r["cells"], fmt(r["St"]), fmt(r["Cd"]))
               for r in rows]

    plot_coefficients([r["case"] for r in rows], os.path.join(outdir, "coefficients.png"), log)
    study = len(rows) > 1
    if study:
        plot_study(rows, os.path.join(outdir, "strouhal.png"), log)
    # velocity: the finest mesh of each kind
    shown = []
    for kind in KINDS:
        mine = [r for r in rows if r["kind"] == kind]
        if mine:
            r = max(mine, key=lambda r: r["cells"] or 0)
            s = sample_velocity(r["case"])
            if s:
                shown.append(("%s, %s cells, t = %.4g s" % (r["name"], r["cells"], float(s[0])), s[1]))
    if shown:
        plot_velocity(shown, os.path.join(outdir, "velocity.png"), log)

    # finest poly (and finest layers) mesh against hex
    measured = {k: [r for r in rows if r["kind"] == k and not math.isnan(r["St"])] for k in KINDS}
    hexes = measured["hex"]
    verdict = []
    for kind in ("poly", "layers"):
        if measured[kind] and hexes:
            p, h = max(measured[kind], key=lambda r: r["cells"]), max(hexes, key=lambda r: r["cells"])
            dev = (p["St"] - h["St"]) / h["St"]
            verdict.append("Finest %s mesh (%s cells) against the hex reference (%s cells): St %.4f vs "
                           "%.4f, %+.2f %% (%s the 2 %% asked for)."
                           % (kind, p["cells"], h["cells"], p["St"], h["St"], 100 * dev,
                              "within" if abs(dev) <= 0.02 else "NOT within"))
    for r in [r for k in KINDS for r in measured[k]]:
        inside = ST_RANGE[0] <= r["St"] <= ST_RANGE[1]
        verdict.append("%s: St %.4f is %s the literature range %.3f-%.3f." % (
            r["name"], r["St"], "inside" if inside else "OUTSIDE", *ST_RANGE))

    with open(os.path.join(outdir, "results.md"), "w") as f:
        f.write("# Cylinder tutorial: results\n\n")
        f.write("Von Karman street behind a cylinder at Re = 195 (thesis 5.3.2), 16 % blockage, slip "
                "side walls, 1 mm slab with slip front and back; pimpleFoam (laminar), the same "
                "schemes and solver settings on every mesh. Written by `Allrun` (`analyse.py`).\n\n")
        f.write("| mesh | cells | St (zero crossings) | St (FFT) | mean Cd | Cl amplitude | cycles used | window (s) |\n")
        f.write("|---|---|---|---|---|---|---|---|\n")
        for r in rows:
            f.write("| %s | %s | %s | %s | %s | %s | %d | %s-%s of %s |\n" % (
                r["name"], r["cells"], fmt(r["St"]), fmt(r["StFFT"]), fmt(r["Cd"]),
                fmt(r["ClAmp"], "%.3f"), r["cycles"], fmt(r["window"][0], "%.1f"),
                fmt(r["window"][1], "%.1f"), fmt(r["tEnd"], "%.1f")))
        f.write("\n```\n%s\n```\n\n" % "\n".join(results))
        if verdict:
            f.write("\n".join("- " + v for v in verdict) + "\n\n")
        f.write("Literature: unconfined Re = 195 gives St = %.3f; the 16 %% blockage raises it, to at "
                "most about %.3f (see README.md for the references and the estimate).\n\n"
                % (ST_UNCONFINED, ST_RANGE[1]))
        f.write("![lift and drag coefficients](coefficients.png)\n\n")
        if study:
            f.write("![St and Cd against cell count](strouhal.png)\n\n")
        if shown:
            f.write("![velocity magnitude at the end](velocity.png)\n")
    print("\n".join(results))


if __name__ == "__main__":
    main(sys.argv)
