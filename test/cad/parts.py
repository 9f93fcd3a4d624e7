"""Issue 17: a seeded generator of real CAD parts (Gmsh OpenCASCADE from Python).

Every part class is a function build(rng, gmsh, k) that builds one OpenCASCADE model in the
current (empty) Gmsh model from the draws of `rng` (a random.Random), adds its physical groups,
synchronizes, and returns its metadata:

    {"class", "desc", "feature": smallest feature length (sizes are chosen from it),
     "groups": ["3:solid", "2:walls", ...] (dim:name of every physical group; [] when none)}

`k` (the part's number within its class) picks the variant, so every class covers all its
variants; the dimensions, counts and placements come from `rng`. A draw that OpenCASCADE cannot
build (or that breaks the class's own rules: a single solid, clearances, the mesh budget) raises
Redraw or fails inside OCC; build_part() then draws again with the next attempt's seed, so the
generated set is always the same for a given base seed.

Scale: dimensions of order 0.1-1 (think decimetres), smallest features (holes, walls, fillets,
ligaments) of 0.07-0.12. The smallest feature is what the coarsest mesh resolves with two
elements; the meshes are uniform (Mesh.MeshSizeMax), so a part whose smallest feature is tiny
against its size would need a huge fine mesh: build_part() redraws parts whose estimated finest
mesh exceeds the budget (ESTIMATE_LIMIT tets), which is why the features are chunky.
Thin features (walls of shells, tube walls) are the exception the issue asks for ("walls 1-3
elements thick"): their "feature" is 1.5 times the wall thickness, so the wall is 1.33 elements
thick at the coarsest size and 2.67 at the finest.
"""
import math
import random

# ----------------------------------------------------------------- the size ladder (make_meshes)

LEVELS = 4
RATIO = 2.0            # coarsest size / finest size
TETS_PER_H3 = 5.0      # Gmsh Delaunay, uniform size h: about 5 tets per h^3 of volume
ESTIMATE_LIMIT = 45000  # redraw a part whose estimated finest mesh has more tets than this
MAX_ATTEMPTS = 12


def sizes(feature):
    """The 4 mesh sizes of a part: feature/2 (two elements across the smallest feature), then
    geometric steps down to feature/(2*RATIO)."""
    h0 = feature / 2.0
    return [h0 * RATIO ** (-k / (LEVELS - 1.0)) for k in range(LEVELS)]


class Redraw(Exception):
    """The draw breaks the class's rules: draw again with the next seed."""


# ----------------------------------------------------------------- helpers

E = 1e-6


def U(rng, a, b):
    """A uniform draw in [a, b]; an empty range (a > b: the draw's other dimensions leave no room)
    is a Redraw, never a silent draw from [b, a]."""
    if a > b + 1e-12:
        raise Redraw("empty range [%.4g, %.4g]" % (a, b))
    return rng.uniform(a, b)


def volumes(gmsh):
    return [t for d, t in gmsh.model.occ.getEntities(3)]


def one_volume(gmsh, out):
    vs = [t for d, t in out if d == 3]
    if len(vs) != 1 or len(volumes(gmsh)) != 1:
        raise Redraw("boolean gave %d volumes (model has %d)" % (len(vs), len(volumes(gmsh))))
    return vs[0]


def fuse(gmsh, a, bs):
    out, _ = gmsh.model.occ.fuse([(3, a)], [(3, b) for b in bs])
    return one_volume(gmsh, out)


def cut(gmsh, a, bs):
    out, _ = gmsh.model.occ.cut([(3, a)], [(3, b) for b in bs])
    return one_volume(gmsh, out)


def intersect(gmsh, a, bs):
    out, _ = gmsh.model.occ.intersect([(3, a)], [(3, b) for b in bs])
    return one_volume(gmsh, out)


def curves_in(gmsh, x0, y0, z0, x1, y1, z1, e=1e-5):
    return [t for d, t in gmsh.model.occ.getEntitiesInBoundingBox(x0 - e, y0 - e, z0 - e, x1 + e, y1 + e, z1 + e, 1)]


def surfaces_in(gmsh, x0, y0, z0, x1, y1, z1, e=1e-5):
    return [t for d, t in gmsh.model.occ.getEntitiesInBoundingBox(x0 - e, y0 - e, z0 - e, x1 + e, y1 + e, z1 + e, 2)]


def fillet(gmsh, v, curves, r):
    if not curves:
        raise Redraw("no curves to fillet")
    out = gmsh.model.occ.fillet([v], curves, [r], removeVolume=True)
    return one_volume(gmsh, out)


def chamfer(gmsh, v, curves, surface, d):
    if not curves:
        raise Redraw("no curves to chamfer")
    out = gmsh.model.occ.chamfer([v], curves, [surface] * len(curves), [d], removeVolume=True)
    return one_volume(gmsh, out)


def place_discs(rng, radii, x0, x1, y0, y1, gap, existing=(), tries=300, avoid=()):
    """Random centres of discs of the given radii inside [x0,x1]x[y0,y1], at least `gap` from the
    rectangle's sides and from each other (and from `existing` discs (x, y, r) and the `avoid`
    rectangles (xa, ya, xb, yb))."""
    placed = list(existing)

    def clear_of_rects(x, y, r):
        for xa, ya, xb, yb in avoid:
            dx, dy = max(xa - x, 0.0, x - xb), max(ya - y, 0.0, y - yb)
            if math.hypot(dx, dy) < r + gap:
                return False
        return True
    out = []
    for r in radii:
        for _ in range(tries):
            lo_x, hi_x, lo_y, hi_y = x0 + r + gap, x1 - r - gap, y0 + r + gap, y1 - r - gap
            if lo_x > hi_x or lo_y > hi_y:
                raise Redraw("no room for a disc of radius %.3g" % r)
            x, y = U(rng, lo_x, hi_x), U(rng, lo_y, hi_y)
            if all(math.hypot(x - a, y - b) >= r + c + gap for a, b, c in placed) and clear_of_rects(x, y, r):
                placed.append((x, y, r))
                out.append((x, y, r))
                break
        else:
            raise Redraw("could not place %d discs" % len(radii))
    return out


def place_some(rng, n, r, x0, x1, y0, y1, gap, existing=(), avoid=(), least=0):
    """Up to n discs of radius r (as place_discs): as many as fit, at least `least`."""
    for m in range(n, least - 1, -1):
        try:
            return place_discs(rng, [r] * m, x0, x1, y0, y1, gap, existing, avoid=avoid)
        except Redraw:
            continue
    raise Redraw("could not place %d discs of radius %.3g" % (least, r))


def sketch_polygon(gmsh, pts, z=0.0):
    """Closed polyline in the plane z: returns its curve loop."""
    o = gmsh.model.occ
    p = [o.addPoint(x, y, z) for x, y in pts]
    lines = [o.addLine(p[i], p[(i + 1) % len(p)]) for i in range(len(p))]
    return o.addCurveLoop(lines)


def sketch_rounded_rect(gmsh, x0, y0, x1, y1, rc, z=0.0):
    """Rectangle with corner arcs of radius rc: its curve loop."""
    o = gmsh.model.occ
    P = lambda x, y: o.addPoint(x, y, z)  # noqa: E731
    pts = [P(x0 + rc, y0), P(x1 - rc, y0), P(x1, y0 + rc), P(x1, y1 - rc), P(x1 - rc, y1), P(x0 + rc, y1),
           P(x0, y1 - rc), P(x0, y0 + rc)]
    cen = [P(x1 - rc, y0 + rc), P(x1 - rc, y1 - rc), P(x0 + rc, y1 - rc), P(x0 + rc, y0 + rc)]
    c = [o.addLine(pts[0], pts[1]), o.addCircleArc(pts[1], cen[0], pts[2]), o.addLine(pts[2], pts[3]),
         o.addCircleArc(pts[3], cen[1], pts[4]), o.addLine(pts[4], pts[5]), o.addCircleArc(pts[5], cen[2], pts[6]),
         o.addLine(pts[6], pts[7]), o.addCircleArc(pts[7], cen[3], pts[0])]
    return o.addCurveLoop(c)


def sketch_slot(gmsh, xa, ya, xb, yb, r, z=0.0):
    """Stadium (slot) from centre (xa, ya) to (xb, yb), half-width r: its curve loop."""
    o = gmsh.model.occ
    L = math.hypot(xb - xa, yb - ya)
    ux, uy = (xb - xa) / L, (yb - ya) / L
    nx, ny = -uy, ux
    P = lambda x, y: o.addPoint(x, y, z)  # noqa: E731
    a1, a2 = P(xa + r * nx, ya + r * ny), P(xa - r * nx, ya - r * ny)
    b1, b2 = P(xb + r * nx, yb + r * ny), P(xb - r * nx, yb - r * ny)
    ca, cb = P(xa, ya), P(xb, yb)
    # the arcs are split at their far points (a circle arc must be < 180 deg)
    fa, fb = P(xa - r * ux, ya - r * uy), P(xb + r * ux, yb + r * uy)
    c = [o.addLine(a2, b2), o.addCircleArc(b2, cb, fb), o.addCircleArc(fb, cb, b1), o.addLine(b1, a1),
         o.addCircleArc(a1, ca, fa), o.addCircleArc(fa, ca, a2)]
    return o.addCurveLoop(c)


def circle_loop(gmsh, x, y, r, z=0.0):
    o = gmsh.model.occ
    return o.addCurveLoop([o.addCircle(x, y, z, r)])


def extrude_solid(gmsh, surf, dz, z0=None):
    out = gmsh.model.occ.extrude([(2, surf)], 0, 0, dz)
    vs = [t for d, t in out if d == 3]
    if len(vs) != 1:
        raise Redraw("extrusion gave %d volumes" % len(vs))
    return vs[0]


def remove_dangling(gmsh):
    """After a fragment with surfaces larger than the solid: remove the surface pieces that bound
    no volume and are embedded in none (the parts outside the solid)."""
    o = gmsh.model.occ
    o.synchronize()
    embedded = set()
    for d, v in gmsh.model.getEntities(3):
        for dd, t in gmsh.model.mesh.getEmbedded(3, v):
            if dd == 2:
                embedded.add(t)
    bounding = set()
    for d, v in gmsh.model.getEntities(3):
        for dd, t in gmsh.model.getBoundary([(3, v)], oriented=False):
            bounding.add(abs(t))
    loose = [(2, s) for d, s in gmsh.model.getEntities(2) if s not in bounding and s not in embedded]
    if loose:
        o.remove(loose, recursive=True)
    o.synchronize()
    # curves and points left over (a free surface's remnants)
    used_c = set()
    for d, s in gmsh.model.getEntities(2):
        for dd, c in gmsh.model.getBoundary([(2, s)], oriented=False):
            used_c.add(abs(c))
    for d, v in gmsh.model.getEntities(3):
        for dd, t in gmsh.model.mesh.getEmbedded(3, v):
            if dd == 1:
                used_c.add(t)
    loose_c = [(1, c) for d, c in gmsh.model.getEntities(1) if c not in used_c]
    if loose_c:
        o.remove(loose_c, recursive=True)
        o.synchronize()
    return embedded


def bbox(gmsh, dim, tag):
    return gmsh.model.getBoundingBox(dim, tag)


def on_plane(gmsh, s, axis, value, eps=1e-5):
    b = bbox(gmsh, 2, s)
    return abs(b[axis] - value) < eps and abs(b[axis + 3] - value) < eps


def add_group(gmsh, dim, tags, name):
    tags = sorted(set(tags))
    if not tags:
        return None
    t = gmsh.model.addPhysicalGroup(dim, tags)
    gmsh.model.setPhysicalName(dim, t, name)
    return "%d:%s" % (dim, name)


def boundary_surfaces(gmsh, vols):
    out = set()
    for d, t in gmsh.model.getBoundary([(3, v) for v in vols], combined=True, oriented=False):
        out.add(abs(t))
    return out


def tag_single(gmsh, v, name="solid", planes=True):
    """A single solid: physical volume `name`; surfaces 'bottom' (planar, at the lowest z),
    'top' (planar, at the highest z) and 'walls' (the rest)."""
    o = gmsh.model.occ
    o.synchronize()
    surfs = boundary_surfaces(gmsh, [v])
    b = bbox(gmsh, 3, v)
    groups = [add_group(gmsh, 3, [v], name)]
    bottom = [s for s in surfs if planes and on_plane(gmsh, s, 2, b[2], 1e-4)]
    top = [s for s in surfs if planes and on_plane(gmsh, s, 2, b[5], 1e-4)]
    walls = [s for s in surfs if s not in bottom and s not in top]
    groups += [add_group(gmsh, 2, bottom, "bottom"), add_group(gmsh, 2, top, "top"), add_group(gmsh, 2, walls, "walls")]
    return [g for g in groups if g]


def rotate_z_to(gmsh, dimTags, t):
    """Rotates entities about the origin so that +z points along direction t."""
    n = math.sqrt(sum(c * c for c in t))
    t = [c / n for c in t]
    ax = (-t[1], t[0], 0.0)
    if math.hypot(ax[0], ax[1]) < 1e-12:
        if t[2] < 0:
            gmsh.model.occ.rotate(dimTags, 0, 0, 0, 1, 0, 0, math.pi)
        return
    gmsh.model.occ.rotate(dimTags, 0, 0, 0, ax[0], ax[1], ax[2], math.acos(max(-1.0, min(1.0, t[2]))))


# ================================================================= boolean

def boolean(rng, gmsh, k):
    o = gmsh.model.occ
    v = k % 6
    F = U(rng, 0.085, 0.115)
    if v == 0:  # drilled block with a spherical dimple
        L, W, H = U(rng, 0.5, 0.65), U(rng, 0.38, 0.5), U(rng, 0.16, 0.26)
        blk = o.addBox(0, 0, 0, L, W, H)
        tools, feats, existing = [], [F, H], []
        if H - F >= 0.05:
            a = U(rng, 0.6, 1.1) * F  # rim radius
            d = U(rng, 0.4, 0.9) * min(H - F, a)
            Rs = (a * a + d * d) / (2 * d)
            (xd, yd, _), = place_discs(rng, [a], 0, L, 0, W, F)
            tools.append(o.addSphere(xd, yd, H + Rs - d, Rs))
            existing = [(xd, yd, a)]
            feats += [H - d, 2 * a]
            dimple = "a spherical dimple (R %.3g, depth %.3g) and " % (Rs, d)
        else:
            dimple = ""
        r = U(rng, 0.5, 0.7) * F
        holes = place_some(rng, rng.randint(1, 3), r, 0, L, 0, W, F, existing, least=1)
        n = len(holes)
        for x, y, _ in holes:
            tools.append(o.addCylinder(x, y, -0.1, 0, 0, H + 0.2, r))
        feats.append(2 * r)
        vol = cut(gmsh, blk, tools)
        desc = "block %.3gx%.3gx%.3g minus %s%d through holes (d %.3g)" % (L, W, H, dimple, n, 2 * r)
    elif v == 1:  # base plate + cylindrical boss + conical top, bored through, corner holes
        L, W = U(rng, 0.5, 0.65), U(rng, 0.5, 0.62)
        Tb = U(rng, 1.0, 1.5) * F
        rb = U(rng, 0.5, 0.65) * F
        r2 = rb + U(rng, 0.9, 1.2) * F
        Rb = r2 + U(rng, 0.2, 0.5) * F
        Hb, hc = U(rng, 1.0, 2.2) * F, U(rng, 1.0, 1.5) * F
        if Rb > min(L, W) / 2 - 0.6 * F:
            raise Redraw("boss too wide for the plate")
        base = o.addBox(0, 0, 0, L, W, Tb)
        boss = o.addCylinder(L / 2, W / 2, Tb, 0, 0, Hb, Rb)
        cone = o.addCone(L / 2, W / 2, Tb + Hb, 0, 0, hc, Rb, r2)
        vol = fuse(gmsh, base, [boss, cone])
        tools = [o.addCylinder(L / 2, W / 2, -0.1, 0, 0, Tb + Hb + hc + 0.2, rb)]
        rh = U(rng, 0.5, 0.65) * F
        holes = place_some(rng, rng.choice([0, 2, 4]), rh, 0, L, 0, W, F, [(L / 2, W / 2, Rb)])
        nh = len(holes)
        for x, y, _ in holes:
            tools.append(o.addCylinder(x, y, -0.1, 0, 0, Tb + 0.2, rh))
        vol = cut(gmsh, vol, tools)
        desc = "plate %.3gx%.3gx%.3g + boss R %.3g + cone to R %.3g, bore d %.3g, %d holes" % (L, W, Tb, Rb, r2, 2 * rb, nh)
        feats = [F, Tb, Hb, hc, 2 * rb, r2 - rb] + ([2 * rh] if nh else [])
    elif v == 2:  # cube intersected with a sphere (rounded die), cross bores
        a = U(rng, 0.36, 0.5)
        Rs = U(rng, 0.62, 0.78) * a
        rc = math.sqrt(Rs * Rs - a * a / 4)
        blk = o.addBox(-a / 2, -a / 2, -a / 2, a, a, a)
        sph = o.addSphere(0, 0, 0, Rs)
        vol = intersect(gmsh, blk, [sph])
        r = U(rng, 0.12, 0.2) * a
        n = rng.randint(1, 3)
        axes = rng.sample([(1, 0, 0), (0, 1, 0), (0, 0, 1)], n)
        tools = [o.addCylinder(-a * ax[0], -a * ax[1], -a * ax[2], 2 * a * ax[0], 2 * a * ax[1], 2 * a * ax[2], r) for ax in axes]
        vol = cut(gmsh, vol, tools)
        desc = "cube %.3g intersected with a sphere R %.3g, %d cross bores d %.3g" % (a, Rs, n, 2 * r)
        feats = [2 * r, rc - r, a / 2 - r]
    elif v == 3:  # block with a ring handle (torus) standing on top, mounting holes
        L, W, H = U(rng, 0.6, 0.75), U(rng, 0.25, 0.35), U(rng, 0.26, 0.32)
        r2 = U(rng, 0.5, 0.6) * F
        r1max = min(H - r2 - 0.01, L / 2 - r2 - F, r2 + 1.4 * F)
        r1min = r2 + 1.0 * F
        if r1max < r1min or 2 * r2 > W - F:
            raise Redraw("no room for the handle")
        r1 = U(rng, r1min, r1max)
        blk = o.addBox(0, 0, 0, L, W, H)
        tor = o.addTorus(L / 2, W / 2, H, r1, r2)
        o.rotate([(3, tor)], L / 2, W / 2, H, 1, 0, 0, math.pi / 2)
        vol = fuse(gmsh, blk, [tor])
        rh = U(rng, 0.5, 0.65) * F
        tools = []
        for x in (U(rng, 0.25, 0.6) * (L / 2 - r1 - r2), L - U(rng, 0.25, 0.6) * (L / 2 - r1 - r2)):
            if x - rh >= F and L / 2 - r1 - r2 - (x if x < L / 2 else L - x) - rh >= 0.5 * F:
                tools.append(o.addCylinder(x, W / 2, -0.1, 0, 0, H + 0.2, rh))
        if tools:
            vol = cut(gmsh, vol, tools)
        desc = "block %.3gx%.3gx%.3g + half-buried torus handle (R %.3g, r %.3g), %d holes" % (L, W, H, r1, r2, len(tools))
        feats = [F, 2 * r2, r1 - r2] + ([2 * rh] if tools else [])
    elif v == 4:  # block + wedge ramp, cross hole, top slot
        L, W, H = U(rng, 0.3, 0.45), U(rng, 0.25, 0.38), U(rng, 0.16, 0.25)
        Lw = U(rng, 1.0, 2.2) * H
        blk = o.addBox(0, 0, 0, L, W, H)
        wd = o.addWedge(0, 0, 0, Lw, H, W, ltx=0)
        o.rotate([(3, wd)], 0, 0, 0, 1, 0, 0, math.pi / 2)
        o.translate([(3, wd)], L, W, 0)
        vol = fuse(gmsh, blk, [wd])
        r = U(rng, 0.5, 0.65) * F
        xh = U(rng, r + F, L - r - F)
        zh = U(rng, r + F, max(r + F, H - r - F)) if H - 2 * (r + F) >= 0 else None
        tools = []
        if zh is not None:
            tools.append(o.addCylinder(xh, -0.1, zh, 0, W + 0.2, 0, r))
        ws, ds = U(rng, 1.0, 1.4) * F, U(rng, 0.5, 0.8) * (H - F)
        xs = U(rng, F, max(F, L - ws - F))
        slot_ok = ds >= 0.6 * F and (zh is None or abs(xs + ws / 2 - xh) > ws / 2 + r + F or zh + r + F < H - ds)
        if slot_ok:
            tools.append(o.addBox(xs, -0.1, H - ds, ws, W + 0.2, ds + 0.1))
        if tools:
            vol = cut(gmsh, vol, tools)
        desc = "block %.3gx%.3gx%.3g + wedge ramp (length %.3g, %.0f deg)%s%s" % (
            L, W, H, Lw, math.degrees(math.atan(H / Lw)), ", cross hole d %.3g" % (2 * r) if zh is not None else "",
            ", top slot %.3g deep" % ds if slot_ok else "")
        feats = [F, 2 * r] + ([ws, ds, H - ds] if slot_ok else [])
    else:  # base plate + intersection of two cylinders (cross vault), optional bore
        R = U(rng, 0.12, 0.18)
        L = 2 * R + U(rng, 2.0, 3.0) * F
        W = 2 * R + U(rng, 2.0, 3.0) * F
        Tb = U(rng, 1.0, 1.5) * F
        cx, cy = L / 2, W / 2
        c1 = o.addCylinder(cx - R - 0.01, cy, Tb, 2 * R + 0.02, 0, 0, R)
        c2 = o.addCylinder(cx, cy - R - 0.01, Tb, 0, 2 * R + 0.02, 0, R)
        bic = intersect(gmsh, c1, [c2])
        base = o.addBox(0, 0, 0, L, W, Tb)
        out, _ = o.fuse([(3, base)], [(3, bic)])
        vol = one_volume(gmsh, out)
        below = o.addBox(-1, -1, -1, L + 2, W + 2, 1)
        vol = cut(gmsh, vol, [below])
        bore = rng.random() < 0.6
        rb = U(rng, 0.3, 0.45) * R
        if bore:
            vol = cut(gmsh, vol, [o.addCylinder(cx, cy, -0.1, 0, 0, Tb + R + 0.2, rb)])
        desc = "plate %.3gx%.3gx%.3g + two-cylinder intersection (R %.3g)%s" % (L, W, Tb, R, ", bore d %.3g" % (2 * rb) if bore else "")
        feats = [F, Tb] + ([2 * rb, R - rb] if bore else [])
    groups = tag_single(gmsh, vol)
    return {"desc": desc, "feature": min(feats), "groups": groups}


# ================================================================= fillet_chamfer

def fillet_chamfer(rng, gmsh, k):
    o = gmsh.model.occ
    v = k % 6
    F = U(rng, 0.08, 0.11)
    if v == 0:  # block, vertical edges filleted, top edges chamfered
        L, W, H = U(rng, 0.4, 0.58), U(rng, 0.3, 0.45), U(rng, 0.18, 0.28)
        vol = o.addBox(0, 0, 0, L, W, H)
        rf = U(rng, 1.0, 1.6) * F
        vert = [c for c in curves_in(gmsh, 0, 0, 0, L, W, H) if abs(o.getBoundingBox(1, c)[5] - o.getBoundingBox(1, c)[2] - H) < 1e-5]
        vol = fillet(gmsh, vol, vert, rf)
        dc = U(rng, 0.7, 1.0) * F
        top = surfaces_in(gmsh, 0, 0, H, L, W, H)
        vol = chamfer(gmsh, vol, curves_in(gmsh, 0, 0, H, L, W, H), top[0], dc)
        desc = "block %.3gx%.3gx%.3g, vertical edges filleted r %.3g, top edges chamfered %.3g" % (L, W, H, rf, dc)
        feats = [F, rf, dc * math.sqrt(2), H - dc]
    elif v == 1:  # L-bracket, re-entrant edge filleted (concave), outer corner rounded, holes
        T = U(rng, 1.0, 1.4) * F
        Lb, Hu, W = U(rng, 0.5, 0.62), U(rng, 0.4, 0.52), U(rng, 0.25, 0.38)
        vol = fuse(gmsh, o.addBox(0, 0, 0, Lb, W, T), [o.addBox(0, 0, 0, T, W, Hu)])
        rin = U(rng, 0.8, 1.5) * F
        vol = fillet(gmsh, vol, curves_in(gmsh, T, 0, T, T, W, T), rin)
        outer = rng.random() < 0.6
        if outer:
            vol = fillet(gmsh, vol, curves_in(gmsh, 0, 0, 0, 0, W, 0), rin + T)
        rh = U(rng, 0.5, 0.65) * F
        tools = []
        for x, y, _ in place_some(rng, rng.randint(1, 2), rh, T + rin, Lb, 0, W, F):
            tools.append(o.addCylinder(x, y, -0.1, 0, 0, T + 0.2, rh))
        for z, y, _ in place_some(rng, rng.randint(0, 2), rh, T + rin, Hu, 0, W, F):
            tools.append(o.addCylinder(-0.1, y, z, T + 0.2, 0, 0, rh))
        if tools:
            vol = cut(gmsh, vol, tools)
        desc = "L-bracket %.3gx%.3gx%.3g, wall %.3g, re-entrant edge filleted r %.3g%s, %d holes d %.3g" % (
            Lb, W, Hu, T, rin, ", outer corner r %.3g" % (rin + T) if outer else "", len(tools), 2 * rh)
        feats = [F, T, rin, 2 * rh]
    elif v == 2:  # plate + cylindrical boss: root fillet (concave circle), top chamfer, optional bore
        L, W = U(rng, 0.4, 0.55), U(rng, 0.35, 0.5)
        Tb, Rb = U(rng, 1.0, 1.6) * F, U(rng, 0.09, 0.14)
        rf, dc = U(rng, 0.8, 1.0) * F, U(rng, 0.7, 0.9) * F
        Hb = rf + dc + U(rng, 1.0, 1.5) * F
        cx, cy = L / 2, W / 2
        vol = fuse(gmsh, o.addBox(0, 0, 0, L, W, Tb), [o.addCylinder(cx, cy, Tb, 0, 0, Hb, Rb)])
        vol = fillet(gmsh, vol, curves_in(gmsh, cx - Rb, cy - Rb, Tb, cx + Rb, cy + Rb, Tb), rf)
        top = surfaces_in(gmsh, cx - Rb, cy - Rb, Tb + Hb, cx + Rb, cy + Rb, Tb + Hb)
        vol = chamfer(gmsh, vol, curves_in(gmsh, cx - Rb, cy - Rb, Tb + Hb, cx + Rb, cy + Rb, Tb + Hb), top[0], dc)
        rb = U(rng, 0.5, 0.7) * F
        bore = Rb - rb - dc >= 0.8 * F and rng.random() < 0.7
        if bore:
            vol = cut(gmsh, vol, [o.addCylinder(cx, cy, -0.1, 0, 0, Tb + Hb + 0.2, rb)])
        desc = "plate %.3gx%.3gx%.3g + boss R %.3g h %.3g, root fillet r %.3g, top chamfer %.3g%s" % (
            L, W, Tb, Rb, Hb, rf, dc, ", bore d %.3g" % (2 * rb) if bore else "")
        feats = [F, Tb, rf, dc * math.sqrt(2), Hb - dc - rf] + ([2 * rb, Rb - rb - dc] if bore else [])
    elif v == 3:  # stepped block: concave step edge filleted, convex step edge chamfered
        L, W = U(rng, 0.38, 0.52), U(rng, 0.25, 0.38)
        H1, H2 = U(rng, 1.3, 2.0) * F, U(rng, 1.3, 2.0) * F
        Ls = U(rng, 0.4, 0.6) * L
        vol = fuse(gmsh, o.addBox(0, 0, 0, L, W, H1), [o.addBox(0, 0, 0, Ls, W, H1 + H2)])
        rin = U(rng, 0.6, 1.0) * F
        vol = fillet(gmsh, vol, curves_in(gmsh, Ls, 0, H1, Ls, W, H1), rin)
        dc = U(rng, 0.7, 0.9) * F
        top = surfaces_in(gmsh, 0, 0, H1 + H2, Ls, W, H1 + H2)
        vol = chamfer(gmsh, vol, curves_in(gmsh, Ls, 0, H1 + H2, Ls, W, H1 + H2), top[0], dc)
        end = rng.random() < 0.5
        if end:
            low = surfaces_in(gmsh, Ls + rin, 0, H1, L, W, H1)
            vol = chamfer(gmsh, vol, curves_in(gmsh, L, 0, H1, L, W, H1), low[0], dc)
        desc = "stepped block %.3gx%.3g, heights %.3g/%.3g, step fillet r %.3g, chamfers %.3g" % (L, W, H1, H1 + H2, rin, dc)
        feats = [F, H1, H2, rin, dc * math.sqrt(2), L - Ls - rin - (dc if end else 0)]
    elif v == 4:  # block with a pocket: pocket corners filleted, floor edges filleted, rim chamfered
        L, W, H = U(rng, 0.42, 0.55), U(rng, 0.32, 0.45), U(rng, 0.2, 0.28)
        wall, floor = U(rng, 1.0, 1.5) * F, U(rng, 1.0, 1.4) * F
        dp = H - floor
        vol = cut(gmsh, o.addBox(0, 0, 0, L, W, H), [o.addBox(wall, wall, floor, L - 2 * wall, W - 2 * wall, H)])
        r = U(rng, 0.8, 1.1) * F
        vert = [c for c in curves_in(gmsh, wall, wall, floor, L - wall, W - wall, H)
                if abs(o.getBoundingBox(1, c)[5] - o.getBoundingBox(1, c)[2] - dp) < 1e-5]
        vol = fillet(gmsh, vol, vert, r)
        floor_fillet = rng.random() < 0.5
        r2 = U(rng, 0.8, 1.0) * F
        if floor_fillet:
            vol = fillet(gmsh, vol, curves_in(gmsh, wall, wall, floor, L - wall, W - wall, floor), r2)
        dc = U(rng, 0.7, 0.9) * F
        top = [s for s in surfaces_in(gmsh, 0, 0, H, L, W, H)]
        vol = chamfer(gmsh, vol, curves_in(gmsh, wall, wall, H, L - wall, W - wall, H), top[0], dc)
        desc = "block %.3gx%.3gx%.3g, pocket %.3g deep (walls %.3g), corner fillets r %.3g%s, rim chamfer %.3g" % (
            L, W, H, dp, wall, r, ", floor fillets r %.3g" % r2 if floor_fillet else "", dc)
        feats = [F, wall, floor, r, dc * math.sqrt(2)] + ([r2] if floor_fillet else [])
    else:  # shaft with a flange: concave root circles filleted, shaft ends chamfered, bolt holes
        Rs = U(rng, 0.1, 0.14)
        Rf, Tf = Rs + U(rng, 1.6, 2.4) * F, U(rng, 1.0, 1.5) * F
        rf, dc = U(rng, 0.8, 1.0) * F, U(rng, 0.5, 0.7) * F
        if dc > 0.6 * Rs:
            raise Redraw("end chamfer too large for the shaft")
        zf = rf + dc + U(rng, 1.0, 2.0) * F
        Ls = zf + Tf + rf + dc + U(rng, 1.0, 2.5) * F
        vol = fuse(gmsh, o.addCylinder(0, 0, 0, 0, 0, Ls, Rs), [o.addCylinder(0, 0, zf, 0, 0, Tf, Rf)])
        roots = curves_in(gmsh, -Rs, -Rs, zf, Rs, Rs, zf) + curves_in(gmsh, -Rs, -Rs, zf + Tf, Rs, Rs, zf + Tf)
        vol = fillet(gmsh, vol, roots, rf)
        for z in (0, Ls):
            s = surfaces_in(gmsh, -Rs, -Rs, z, Rs, Rs, z)
            vol = chamfer(gmsh, vol, curves_in(gmsh, -Rs, -Rs, z, Rs, Rs, z), s[0], dc)
        n = rng.choice([0, 3, 4, 6])
        rh = U(rng, 0.5, 0.6) * F
        Rbc = (Rs + rf + Rf) / 2
        if n and (Rf - Rbc - rh < 0.8 * F or Rbc - rh - Rs - rf < 0.5 * F or 2 * Rbc * math.sin(math.pi / n) - 2 * rh < F):
            n = 0
        if n:
            a0 = U(rng, 0, math.pi)
            vol = cut(gmsh, vol, [o.addCylinder(Rbc * math.cos(a0 + 2 * math.pi * i / n), Rbc * math.sin(a0 + 2 * math.pi * i / n),
                                                zf - 0.1, 0, 0, Tf + 0.2, rh) for i in range(n)])
        desc = "shaft R %.3g L %.3g + flange R %.3g t %.3g, root fillets r %.3g, end chamfers %.3g, %d bolt holes" % (
            Rs, Ls, Rf, Tf, rf, dc, n)
        feats = [F, Tf, rf, dc * math.sqrt(2), Rf - Rs - rf, zf - rf - dc, Ls - zf - Tf - rf - dc] + ([2 * rh] if n else [])
    groups = tag_single(gmsh, vol)
    return {"desc": desc, "feature": min(feats), "groups": groups}


# ================================================================= plate

def plate(rng, gmsh, k):
    o = gmsh.model.occ
    v = k % 5
    F = U(rng, 0.075, 0.1)
    if v == 0:  # rectangular plate with through holes
        L, W, T = U(rng, 0.5, 0.75), U(rng, 0.3, 0.5), U(rng, 1.0, 1.4) * F
        r = U(rng, 0.5, 0.8) * F
        holes = place_some(rng, rng.randint(2, 6), r, 0, L, 0, W, F, least=1)
        outer = sketch_polygon(gmsh, [(0, 0), (L, 0), (L, W), (0, W)])
        s = o.addPlaneSurface([outer] + [circle_loop(gmsh, x, y, rr) for x, y, rr in holes])
        vol = extrude_solid(gmsh, s, T)
        desc = "plate %.3gx%.3gx%.3g, %d holes d %.3g (sketch extruded)" % (L, W, T, len(holes), 2 * r)
        feats = [F, T, 2 * r]
    elif v == 1:  # plate with holes and a blind rounded-rectangle pocket
        L, W = U(rng, 0.6, 0.75), U(rng, 0.32, 0.45)
        floor = U(rng, 1.0, 1.2) * F
        dp = U(rng, 0.8, 1.3) * F
        T = floor + dp
        pl, pw = U(rng, 0.3, 0.4) * L, U(rng, 0.4, 0.6) * W
        rc = U(rng, 0.25, 0.45) * min(pl, pw)
        px = U(rng, 1.0, 1.5) * F if rng.random() < 0.5 else L - pl - U(rng, 1.0, 1.5) * F  # at one end
        py = U(rng, F, W - pw - F)
        s = o.addPlaneSurface([sketch_polygon(gmsh, [(0, 0), (L, 0), (L, W), (0, W)])])
        vol = extrude_solid(gmsh, s, T)
        pk = o.addPlaneSurface([sketch_rounded_rect(gmsh, px, py, px + pl, py + pw, rc, T)])
        pocket = extrude_solid(gmsh, pk, -dp)
        r = U(rng, 0.5, 0.7) * F
        holes = place_some(rng, rng.randint(1, 4), r, 0, L, 0, W, F, avoid=[(px, py, px + pl, py + pw)], least=1)
        tools = [pocket] + [o.addCylinder(x, y, -0.1, 0, 0, T + 0.2, rr) for x, y, rr in holes]
        vol = cut(gmsh, vol, tools)
        desc = "plate %.3gx%.3gx%.3g, blind pocket %.3gx%.3g (r %.3g) %.3g deep, %d holes d %.3g" % (L, W, T, pl, pw, rc, dp, len(holes), 2 * r)
        feats = [F, floor, dp, 2 * r, 2 * rc]
    elif v == 2:  # rounded outline, slot near one end, counterbored holes
        F = U(rng, 0.09, 0.11)
        L, W = U(rng, 0.6, 0.7), U(rng, 0.45, 0.52)
        dcb, floor = U(rng, 0.8, 1.0) * F, U(rng, 0.9, 1.1) * F
        T = dcb + floor
        Rc = U(rng, 1.0, 1.6) * F
        sw = U(rng, 0.5, 0.7) * F  # slot half-width
        sl = U(rng, 0.5, 0.9) * (W - 2 * (F + sw))  # slot length, along y
        sx = U(rng, F + sw, F + sw + 0.1 * L)
        sy = U(rng, F + sw, W - sl - sw - F)
        s = o.addPlaneSurface([sketch_rounded_rect(gmsh, 0, 0, L, W, Rc), sketch_slot(gmsh, sx, sy, sx, sy + sl, sw)])
        vol = extrude_solid(gmsh, s, T)
        r = U(rng, 0.5, 0.6) * F
        Rcb = r + U(rng, 0.7, 0.9) * F
        holes = place_some(rng, rng.randint(1, 3), Rcb, 0, L, 0, W, 0.8 * F, avoid=[(sx - sw, sy - sw, sx + sw, sy + sl + sw)], least=1)
        tools = []
        for x, y, _ in holes:
            tools += [o.addCylinder(x, y, -0.1, 0, 0, T + 0.2, r), o.addCylinder(x, y, T - dcb, 0, 0, dcb + 0.1, Rcb)]
        vol = cut(gmsh, vol, tools)
        desc = "rounded plate %.3gx%.3gx%.3g (corners R %.3g), slot %.3g wide, %d counterbored holes d %.3g/%.3g" % (
            L, W, T, Rc, 2 * sw, len(holes), 2 * r, 2 * Rcb)
        feats = [0.8 * F, 2 * sw, 2 * r, Rcb - r, dcb, floor]
    elif v == 3:  # circular flange: bolt circle, central bore, optional raised hub
        ri = U(rng, 0.6, 0.9) * F
        rh = U(rng, 0.5, 0.6) * F
        hub = rng.random() < 0.6
        wh = U(rng, 1.0, 1.3) * F  # hub wall
        rin = ri + (wh if hub else 0.0)
        g_in, g_out = U(rng, 0.9, 1.3) * F, U(rng, 0.9, 1.3) * F
        Rbc = rin + g_in + rh
        Ro = Rbc + rh + g_out
        T = U(rng, 1.0, 1.3) * F
        nmax = int(math.pi / math.asin(min(1.0, (2 * rh + F) / (2 * Rbc))))
        n = min(rng.randint(3, 8), nmax)
        if n < 3:
            raise Redraw("bolt circle too small")
        a0 = U(rng, 0, 2 * math.pi / n)
        loops = [circle_loop(gmsh, 0, 0, Ro), circle_loop(gmsh, 0, 0, ri)]
        loops += [circle_loop(gmsh, Rbc * math.cos(a0 + 2 * math.pi * i / n), Rbc * math.sin(a0 + 2 * math.pi * i / n), rh) for i in range(n)]
        vol = extrude_solid(gmsh, o.addPlaneSurface(loops), T)
        hh = U(rng, 1.0, 1.8) * F
        if hub:
            ring = o.addPlaneSurface([circle_loop(gmsh, 0, 0, ri + wh, T), circle_loop(gmsh, 0, 0, ri, T)])
            vol = fuse(gmsh, vol, [extrude_solid(gmsh, ring, hh)])
        desc = "flange R %.3g t %.3g, bore d %.3g, %d bolt holes d %.3g on R %.3g%s" % (
            Ro, T, 2 * ri, n, 2 * rh, Rbc, ", raised hub %.3g high, wall %.3g" % (hh, wh) if hub else "")
        feats = [F, T, 2 * ri, 2 * rh, g_in, g_out, 2 * Rbc * math.sin(math.pi / n) - 2 * rh] + ([wh, hh] if hub else [])
    else:  # L-shaped outline (re-entrant corner), holes, blind polygonal pocket
        L, W = U(rng, 0.5, 0.65), U(rng, 0.45, 0.58)
        a, b = U(rng, 0.35, 0.5) * L, U(rng, 0.3, 0.42) * W  # the notch cut from the (L, W) corner
        floor, dp = U(rng, 1.0, 1.2) * F, U(rng, 0.8, 1.2) * F
        T = floor + dp
        outline = [(0, 0), (L, 0), (L, W - b), (L - a, W - b), (L - a, W), (0, W)]
        vol = extrude_solid(gmsh, o.addPlaneSurface([sketch_polygon(gmsh, outline)]), T)
        # pocket: a triangle or trapezoid in the long leg (y < W - b), clear of the walls by F
        x0, x1, y0, y1 = F, L - F, F, W - b - F
        if y1 - y0 < 1.5 * F:
            raise Redraw("leg too narrow for a pocket")
        xa = U(rng, x0, x0 + 0.3 * (x1 - x0))
        xb = U(rng, x1 - 0.3 * (x1 - x0), x1)
        shape = rng.choice(["triangle", "trapezoid"])
        if shape == "triangle":
            pts = [(xa, y0), (xb, y0), (U(rng, xa + F, xb - F), y1)]
        else:
            inset = U(rng, 0.15, 0.3) * (xb - xa)
            pts = [(xa, y0), (xb, y0), (xb - inset, y1), (xa + inset, y1)]
        pocket = extrude_solid(gmsh, o.addPlaneSurface([sketch_polygon(gmsh, pts, T)]), -dp)
        r = U(rng, 0.5, 0.7) * F
        holes = place_some(rng, rng.randint(1, 3), r, 0, L, 0, W, F, avoid=[(xa, y0, xb, y1), (L - a, W - b, L + 1, W + 1)], least=1)
        tools = [pocket] + [o.addCylinder(x, y, -0.1, 0, 0, T + 0.2, rr) for x, y, rr in holes]
        vol = cut(gmsh, vol, tools)
        desc = "L-shaped plate %.3gx%.3gx%.3g, %s blind pocket %.3g deep, %d holes d %.3g" % (L, W, T, shape, dp, len(holes), 2 * r)
        feats = [F, floor, dp, 2 * r]
    groups = tag_single(gmsh, vol)
    return {"desc": desc, "feature": min(feats), "groups": groups}


# ================================================================= revolved

def _profile_surface(gmsh, pts, spline_between=None):
    """Closed profile in the xz-plane (points (r, z)); spline_between = (i, j, [(r, z), ..]):
    the side from point i to point j is a spline through the given interior points."""
    o = gmsh.model.occ
    p = [o.addPoint(r, 0, z) for r, z in pts]
    curves = []
    n = len(p)
    for i in range(n):
        j = (i + 1) % n
        if spline_between and spline_between[0] == i:
            mids = [o.addPoint(r, 0, z) for r, z in spline_between[2]]
            curves.append(o.addSpline([p[i]] + mids + [p[j]]))
        else:
            curves.append(o.addLine(p[i], p[j]))
    return o.addPlaneSurface([o.addCurveLoop(curves)])


def _revolve(gmsh, s, angle):
    out = gmsh.model.occ.revolve([(2, s)], 0, 0, 0, 0, 0, 1, angle)
    vs = [t for d, t in out if d == 3]
    if len(vs) != 1:
        raise Redraw("revolve gave %d volumes" % len(vs))
    return vs[0]


def revolved(rng, gmsh, k):
    v = k % 6
    F = U(rng, 0.075, 0.1)
    if v in (0, 2):  # off-axis polyline profile: pulley ring with V-groove; partial: ring segment with a notch
        Ri = U(rng, 1.0, 1.5) * F
        gd = U(rng, 0.8, 1.2) * F
        Ro = Ri + gd + U(rng, 1.1, 1.6) * F
        Hz = U(rng, 2.4, 3.0) * F
        if v == 0:
            z1, z2 = U(rng, 0.9, 1.1) * F, Hz - U(rng, 0.9, 1.1) * F
            pts = [(Ri, 0), (Ro, 0), (Ro, z1), (Ro - gd, (z1 + z2) / 2), (Ro, z2), (Ro, Hz), (Ri, Hz)]
            angle = 2 * math.pi
            desc = "pulley: ring R %.3g-%.3g h %.3g with a V-groove %.3g deep, full revolution" % (Ri, Ro, Hz, gd)
            feats = [F, Ro - Ri - gd, z1, Hz - z2]
        else:
            nz = U(rng, 1.0, 1.4) * F
            pts = [(Ri, 0), (Ro, 0), (Ro, Hz - nz), (Ro - gd, Hz - nz), (Ro - gd, Hz), (Ri, Hz)]
            angle = math.radians(U(rng, 90, 270))
            desc = "ring segment R %.3g-%.3g h %.3g with a step notch, revolved %.0f deg" % (Ri, Ro, Hz, math.degrees(angle))
            feats = [F, Ro - Ri - gd, gd, nz, Hz - nz]
        vol = _revolve(gmsh, _profile_surface(gmsh, pts), angle)
    elif v in (1, 3):  # axis on the profile: stepped shaft (full) or a sector of a turned part (partial)
        n = rng.randint(2, 4) if v == 1 else rng.randint(2, 3)
        radii = [U(rng, 1.2, 1.8) * F]
        for i in range(n - 1):
            step = U(rng, 1.0, 1.6) * F * rng.choice([-1, 1])
            r = radii[-1] + step
            if r < 1.0 * F or r > 0.26:
                r = radii[-1] - step
            if r < 1.0 * F or r > 0.26:
                raise Redraw("step radius out of range")
            radii.append(r)
        lengths = [U(rng, 1.2, 2.5) * F for _ in radii]
        pts = [(0, 0)]
        z = 0.0
        chamfered = rng.randrange(n)
        for i, (r, l) in enumerate(zip(radii, lengths)):
            if i == chamfered and (i == n - 1 or radii[i + 1] < r) and l > 1.8 * F:
                c = U(rng, 0.4, 0.6) * min(F, r - (radii[i + 1] if i < n - 1 else 0) - 0.5 * F)
                pts += [(r, z), (r, z + l - c), (r - c, z + l)] if c > 0.2 * F else [(r, z), (r, z + l)]
            else:
                pts += [(r, z), (r, z + l)]
            z += l
        pts.append((0, z))
        clean = [pts[0]]
        for p in pts[1:]:
            if math.hypot(p[0] - clean[-1][0], p[1] - clean[-1][1]) > 1e-9:
                clean.append(p)
        angle = 2 * math.pi if v == 1 else math.radians(U(rng, 60, 300))
        vol = _revolve(gmsh, _profile_surface(gmsh, clean), angle)
        desc = "%s: %d steps, radii %s, length %.3g, %s" % (
            "stepped shaft" if v == 1 else "sector of a turned part", n, "/".join("%.3g" % r for r in radii), z,
            "full revolution (axis on the profile)" if v == 1 else "revolved %.0f deg about an axis on the profile" % math.degrees(angle))
        feats = [F, 2 * min(radii)] + lengths + [abs(a - b) for a, b in zip(radii, radii[1:])]
    elif v == 4:  # spline profile on the axis: a knob / handle
        H = U(rng, 0.35, 0.55)
        n = rng.randint(3, 5)
        rs = [U(rng, 1.3, 2.4) * F for _ in range(n + 2)]
        r0, r1 = rs[0], rs[-1]
        mids = [(rs[i + 1], H * (i + 1) / (n + 1)) for i in range(n)]
        pts = [(0, 0), (r0, 0), (r1, H), (0, H)]
        vol = _revolve(gmsh, _profile_surface(gmsh, pts, (1, 2, mids)), 2 * math.pi)
        desc = "knob: spline profile through %d radii (%.3g-%.3g), height %.3g, full revolution about an axis on the profile" % (
            n + 2, min(rs), max(rs), H)
        feats = [F, 2 * min(rs)]
    else:  # off-axis spline profile, partial revolution: a curved handle / grommet segment
        Rm = U(rng, 0.15, 0.25)
        w, hgt = U(rng, 1.4, 2.0) * F, U(rng, 2.0, 3.0) * F
        # a lens-like profile: flat inner side, spline outer side bulging by b
        b = U(rng, 0.5, 1.0) * F
        pts = [(Rm - w / 2, 0), (Rm + w / 2, 0), (Rm + w / 2, hgt), (Rm - w / 2, hgt)]
        mids = [(Rm + w / 2 + b * math.sin(math.pi * t), hgt * t) for t in (0.25, 0.5, 0.75)]
        angle = math.radians(U(rng, 100, 300))
        vol = _revolve(gmsh, _profile_surface(gmsh, pts, (1, 2, mids)), angle)
        desc = "ring segment with a spline bulge (mean R %.3g, width %.3g, height %.3g), revolved %.0f deg" % (Rm, w, hgt, math.degrees(angle))
        feats = [F, w, hgt]
    groups = tag_single(gmsh, vol)
    return {"desc": desc, "feature": min(feats), "groups": groups}


# ================================================================= swept

def _bent_path(gmsh, rng, Rb, F, nbends):
    """A wire starting at the origin along +z: line, arc bend (radius Rb), line, and optionally a
    second bend out of the first bend's plane. Returns (wire, length)."""
    o = gmsh.model.occ
    L1 = U(rng, 0.15, 0.35)
    p0 = o.addPoint(0, 0, 0)
    p1 = o.addPoint(0, 0, L1)
    c1 = o.addPoint(Rb, 0, L1)
    a1 = math.radians(U(rng, 60, 120))
    p2 = o.addPoint(Rb - Rb * math.cos(a1), 0, L1 + Rb * math.sin(a1))
    curves = [o.addLine(p0, p1), o.addCircleArc(p1, c1, p2)]
    # direction after the bend
    d = (math.sin(a1), 0.0, math.cos(a1))
    L2 = U(rng, 0.15, 0.3)
    q = (Rb - Rb * math.cos(a1) + L2 * d[0], 0.0, L1 + Rb * math.sin(a1) + L2 * d[2])
    p3 = o.addPoint(*q)
    curves.append(o.addLine(p2, p3))
    length = L1 + Rb * a1 + L2
    if nbends > 1:
        # second bend towards +y, in the plane of d and y
        a2 = math.radians(U(rng, 45, 90))
        c2 = o.addPoint(q[0], q[1] + Rb, q[2])
        e = (d[0] * math.cos(a2), math.sin(a2), d[2] * math.cos(a2))
        q2 = (q[0] + Rb * math.sin(a2) * d[0], q[1] + Rb * (1 - math.cos(a2)), q[2] + Rb * math.sin(a2) * d[2])
        p4 = o.addPoint(*q2)
        curves.append(o.addCircleArc(p3, c2, p4))
        L3 = U(rng, 0.12, 0.25)
        p5 = o.addPoint(q2[0] + L3 * e[0], q2[1] + L3 * e[1], q2[2] + L3 * e[2])
        curves.append(o.addLine(p4, p5))
        length += Rb * a2 + L3
    return o.addWire(curves), length


def _pipe(gmsh, section_dimtags, wire, trihedron=""):
    out = gmsh.model.occ.addPipe(section_dimtags, wire, trihedron)
    vs = [t for d, t in out if d == 3]
    if len(vs) != 1:
        raise Redraw("pipe gave %d volumes" % len(vs))
    return vs[0]


def swept(rng, gmsh, k):
    o = gmsh.model.occ
    v = k % 6
    F = U(rng, 0.07, 0.1)
    if v == 0:  # solid rod along a bent path
        r = U(rng, 0.5, 0.7) * F
        Rb = r + U(rng, 1.0, 2.5) * F
        nb = rng.randint(1, 2)
        wire, length = _bent_path(gmsh, rng, Rb, F, nb)
        vol = _pipe(gmsh, [(2, o.addDisk(0, 0, 0, r, r))], wire)
        desc = "rod d %.3g swept along a path with %d bend(s) of radius %.3g (length %.3g)" % (2 * r, nb, Rb, length)
        feats = [2 * r, Rb - r]
    elif v == 1:  # thin tube along a bent path (wall 1-2.5 elements)
        t = U(rng, 0.035, 0.05)
        R = t + U(rng, 1.2, 1.8) * t
        Rb = R + U(rng, 1.0, 2.0) * F
        nb = rng.randint(1, 2)
        wire, length = _bent_path(gmsh, rng, Rb, F, nb)
        s = o.addPlaneSurface([circle_loop(gmsh, 0, 0, R), circle_loop(gmsh, 0, 0, R - t)])
        vol = _pipe(gmsh, [(2, s)], wire)
        desc = "thin tube R %.3g wall %.3g swept along %d bend(s) of radius %.3g (length %.3g)" % (R, t, nb, Rb, length)
        feats = [2 * t, Rb - R]
    elif v == 2:  # twisted bar: loft through rotated sections
        shape = rng.choice(["L", "cross", "rect"])
        a, b = U(rng, 0.18, 0.28), U(rng, 0.12, 0.2)
        tk = U(rng, 1.0, 1.4) * F
        if shape == "L":
            sec = [(-a / 2, -b / 2), (a / 2, -b / 2), (a / 2, -b / 2 + tk), (-a / 2 + tk, -b / 2 + tk), (-a / 2 + tk, b / 2), (-a / 2, b / 2)]
        elif shape == "cross":
            h = tk / 2
            sec = [(-a / 2, -h), (-h, -h), (-h, -b / 2), (h, -b / 2), (h, -h), (a / 2, -h), (a / 2, h), (h, h), (h, b / 2), (-h, b / 2), (-h, h), (-a / 2, h)]
        else:
            b = tk * U(rng, 1.0, 1.5)
            sec = [(-a / 2, -b / 2), (a / 2, -b / 2), (a / 2, b / 2), (-a / 2, b / 2)]
        H = U(rng, 0.5, 0.9)
        twist = math.radians(U(rng, 45, 180))
        N = 8
        wires = []
        for i in range(N + 1):
            ang, z = twist * i / N, H * i / N
            p = [o.addPoint(x * math.cos(ang) - y * math.sin(ang), x * math.sin(ang) + y * math.cos(ang), z) for x, y in sec]
            ls = [o.addLine(p[j], p[(j + 1) % len(p)]) for j in range(len(p))]
            wires.append(o.addWire(ls, checkClosed=True))
        out = o.addThruSections(wires, makeSolid=True, makeRuled=False)
        vs = [t for d, t in out if d == 3]
        if len(vs) != 1:
            raise Redraw("loft gave %d volumes" % len(vs))
        vol = vs[0]
        desc = "twisted bar: %s section %.3gx%.3g (arms %.3g) lofted over %.3g, twist %.0f deg" % (shape, a, b, tk, H, math.degrees(twist))
        feats = [F, tk]
    elif v == 3:  # rectangular bar along an S-shaped B-spline
        w, hh = U(rng, 1.0, 1.6) * F, U(rng, 1.3, 2.2) * F
        H = U(rng, 0.5, 0.8)
        dx = U(rng, 0.15, 0.3)
        cps = [(0, 0, 0), (0, 0, 0.25 * H), (dx, 0, 0.4 * H), (dx, 0, 0.6 * H), (-0.3 * dx, U(rng, -0.1, 0.1), 0.8 * H), (0, 0, H)]
        bs = o.addBSpline([o.addPoint(*c) for c in cps])
        wire = o.addWire([bs])
        rect = o.addRectangle(-w / 2, -hh / 2, 0, w, hh)
        vol = _pipe(gmsh, [(2, rect)], wire, "DiscreteTrihedron")
        desc = "rectangular bar %.3gx%.3g swept along an S-shaped B-spline (height %.3g, offset %.3g)" % (w, hh, H, dx)
        feats = [F, w, hh]
    elif v == 4:  # helical coil spring, flat ends
        r = U(rng, 0.5, 0.65) * F
        Rc = U(rng, 0.1, 0.16)
        p = 2 * r + U(rng, 1.0, 1.8) * F
        n = U(rng, 1.25, 2.5)
        N = int(16 * n) + 1
        pts = [o.addPoint(Rc * math.cos(2 * math.pi * n * i / N), Rc * math.sin(2 * math.pi * n * i / N), p * n * i / N) for i in range(N + 1)]
        wire = o.addWire([o.addSpline(pts)])
        d = o.addDisk(0, 0, 0, r, r)
        rotate_z_to(gmsh, [(2, d)], (0, 2 * math.pi * Rc, p))
        o.translate([(2, d)], Rc, 0, 0)
        vol = _pipe(gmsh, [(2, d)], wire, "Frenet")
        desc = "coil spring: wire d %.3g, coil R %.3g, pitch %.3g, %.2f turns" % (2 * r, Rc, p, n)
        feats = [2 * r, p - 2 * r, Rc - r]
    else:  # C-shaped handle: elliptical section along a half circle, mounting pads
        a, b = U(rng, 0.55, 0.75) * F, U(rng, 0.8, 1.1) * F
        Rp = U(rng, 0.14, 0.22)
        # path: half circle in the xz-plane from (0,0,0) up and over to (2Rp, 0, 0), tangent +z at the start
        o_ = gmsh.model.occ
        p0, c, p1, p2 = o_.addPoint(0, 0, 0), o_.addPoint(Rp, 0, 0), o_.addPoint(Rp, 0, Rp), o_.addPoint(2 * Rp, 0, 0)
        wire = o_.addWire([o_.addCircleArc(p0, c, p1), o_.addCircleArc(p1, c, p2)])
        sec = o_.addEllipse(0, 0, 0, b, a) if b >= a else o_.addEllipse(0, 0, 0, a, b)
        s = o_.addPlaneSurface([o_.addCurveLoop([sec])])
        handle = _pipe(gmsh, [(2, s)], wire)
        pw, pt = 2 * b + U(rng, 1.2, 2.0) * F, U(rng, 1.0, 1.4) * F
        base = o_.addBox(-pw / 2, -pw / 2, -pt, 2 * Rp + pw, pw, pt)
        vol = fuse(gmsh, base, [handle])
        desc = "C-handle: elliptical section %.3gx%.3g swept along a half circle R %.3g, on a base plate %.3g thick" % (2 * a, 2 * b, Rp, pt)
        feats = [F, 2 * min(a, b), pt, 2 * Rp - 2 * b]
    groups = tag_single(gmsh, vol)
    return {"desc": desc, "feature": min(feats), "groups": groups}


# ================================================================= thin_wall

def thin_wall(rng, gmsh, k):
    o = gmsh.model.occ
    v = k % 6
    t = U(rng, 0.038, 0.055)
    if v == 0:  # open box (cup)
        L, W, H = U(rng, 0.35, 0.5), U(rng, 0.25, 0.38), U(rng, 0.18, 0.3)
        tb = U(rng, 1.0, 1.5) * t
        vol = cut(gmsh, o.addBox(0, 0, 0, L, W, H), [o.addBox(t, t, tb, L - 2 * t, W - 2 * t, H)])
        desc = "open box %.3gx%.3gx%.3g, wall %.3g, bottom %.3g" % (L, W, H, t, tb)
    elif v == 1:  # sealed hollow box (internal void)
        L, W, H = U(rng, 0.3, 0.42), U(rng, 0.22, 0.32), U(rng, 0.18, 0.26)
        vol = cut(gmsh, o.addBox(0, 0, 0, L, W, H), [o.addBox(t, t, t, L - 2 * t, W - 2 * t, H - 2 * t)])
        desc = "sealed hollow box %.3gx%.3gx%.3g, wall %.3g (internal void)" % (L, W, H, t)
    elif v == 2:  # cylindrical cup, optional rim lip
        R, H = U(rng, 0.14, 0.22), U(rng, 0.18, 0.32)
        tb = U(rng, 1.0, 1.5) * t
        lip = rng.random() < 0.5
        w = U(rng, 1.2, 2.0) * t
        body = o.addCylinder(0, 0, 0, 0, 0, H, R)
        if lip:  # an outward rim lip, as thick as the wall
            body = fuse(gmsh, body, [o.addCylinder(0, 0, H - t, 0, 0, t, R + w)])
        vol = cut(gmsh, body, [o.addCylinder(0, 0, tb, 0, 0, H, R - t)])
        desc = "cylindrical cup R %.3g h %.3g, wall %.3g, bottom %.3g%s" % (R, H, t, tb, ", rim lip" if lip else "")
    elif v == 3:  # tube with a flange at one end
        R, Lt = U(rng, 0.1, 0.16), U(rng, 0.3, 0.5)
        w, tf = U(rng, 2.0, 3.0) * t, U(rng, 1.0, 1.5) * t
        tube = o.addCylinder(0, 0, 0, 0, 0, Lt, R)
        fl = o.addCylinder(0, 0, 0, 0, 0, tf, R + w)
        vol = fuse(gmsh, tube, [fl])
        vol = cut(gmsh, vol, [o.addCylinder(0, 0, -0.1, 0, 0, Lt + 0.2, R - t)])
        desc = "flanged tube R %.3g L %.3g, wall %.3g, flange %.3g wide %.3g thick" % (R, Lt, t, w, tf)
    elif v == 4:  # rounded open box: cut of offset bodies (filleted outer box minus filleted inner box)
        L, W, H = U(rng, 0.35, 0.48), U(rng, 0.25, 0.36), U(rng, 0.18, 0.28)
        Ro = U(rng, 2.0, 3.0) * t
        tb = U(rng, 1.0, 1.4) * t
        outer = o.addBox(0, 0, 0, L, W, H)
        outer = fillet(gmsh, outer, [c for c in curves_in(gmsh, 0, 0, 0, L, W, H)
                                     if abs(o.getBoundingBox(1, c)[5] - o.getBoundingBox(1, c)[2] - H) < 1e-5], Ro)
        inner = o.addBox(t, t, tb, L - 2 * t, W - 2 * t, H)
        inner_edges = [c for c in curves_in(gmsh, t, t, tb, L - t, W - t, tb + H)
                       if abs(o.getBoundingBox(1, c)[5] - o.getBoundingBox(1, c)[2] - H) < 1e-5]
        out = o.fillet([inner], inner_edges, [Ro - t], removeVolume=True)
        inner = [x for d, x in out if d == 3][0]
        vol = cut(gmsh, outer, [inner])
        desc = "rounded open box %.3gx%.3gx%.3g (corner R %.3g), wall %.3g: filleted box minus its offset" % (L, W, H, Ro, t)
    else:  # hollowed with addThickSolid: a box + cylinder boss union, open at the top
        L, W, H = U(rng, 0.35, 0.45), U(rng, 0.25, 0.35), U(rng, 0.15, 0.22)
        Rb, Hb = U(rng, 2.4, 3.2) * t, U(rng, 0.06, 0.12)
        if Rb - t < 1.2 * t:
            raise Redraw("boss too narrow to hollow")
        body = fuse(gmsh, o.addBox(0, 0, 0, L, W, H), [o.addCylinder(L / 2, W / 2, H, 0, 0, Hb, Rb)])
        o.synchronize()
        top = surfaces_in(gmsh, L / 2 - Rb, W / 2 - Rb, H + Hb, L / 2 + Rb, W / 2 + Rb, H + Hb)
        out = o.addThickSolid(body, top, -t)
        o.remove([(3, body)], recursive=True)
        vs = volumes(gmsh)
        if len(vs) != 1:
            raise Redraw("thick solid gave %d volumes" % len(vs))
        vol = vs[0]
        desc = "box %.3gx%.3gx%.3g with a boss R %.3g, hollowed by addThickSolid (wall %.3g), open at the boss" % (L, W, H, Rb, t)
    groups = tag_single(gmsh, vol)
    return {"desc": desc, "feature": 2 * t, "groups": groups, "wall": t}


# ================================================================= fragments (assemblies)

def _tag_assembly(gmsh):
    """Physical volume per body, physical surface per body's outer wall and per interface."""
    o = gmsh.model.occ
    o.synchronize()
    vols = [t for d, t in gmsh.model.getEntities(3)]
    groups = []
    owners = {}
    for i, v in enumerate(vols):
        groups.append(add_group(gmsh, 3, [v], "body%d" % i))
        for d, s in gmsh.model.getBoundary([(3, v)], oriented=False):
            owners.setdefault(abs(s), []).append(i)
    by_name = {}
    for s, own in sorted(owners.items()):
        name = "body%d_wall" % own[0] if len(own) == 1 else "interface_%d_%d" % tuple(sorted(own)[:2])
        by_name.setdefault(name, []).append(s)
    for name, ss in sorted(by_name.items()):
        groups.append(add_group(gmsh, 2, ss, name))
    return [g for g in groups if g]


def _fragment_all(gmsh):
    o = gmsh.model.occ
    ents = o.getEntities(3)
    out, _ = o.fragment(ents[:1], ents[1:])
    o.synchronize()
    return [t for d, t in gmsh.model.getEntities(3)]


def fragments(rng, gmsh, k):
    o = gmsh.model.occ
    v = (k // 2) % 5
    physical = k % 2 == 0
    F = U(rng, 0.08, 0.11)
    if v == 0:  # two blocks side by side sharing part of a face
        LA, WA, HA = U(rng, 0.25, 0.38), U(rng, 0.34, 0.42), U(rng, 0.26, 0.34)
        LB = U(rng, 0.2, 0.32)
        flush = rng.random() < 0.5
        # B's face on A's +x face: each of its edges set in or out by 1-1.6 F (the bottom flush or not)
        yb = rng.choice([-1, 1]) * U(rng, 1.0, 1.6) * F
        ye = WA + rng.choice([-1, 1]) * U(rng, 1.0, 1.6) * F
        zb = 0.0 if flush else U(rng, 1.0, 1.5) * F
        ze = HA + rng.choice([-1, 1]) * U(rng, 1.0, 1.5) * F
        if min(WA, ye) - max(0, yb) < 1.2 * F:
            ye = 2 * WA - ye  # B's far edge out instead of in
        if min(HA, ze) - max(0, zb) < 1.2 * F:
            ze = 2 * HA - ze
        WB, HB = ye - yb, ze - zb
        if min(WA, ye) - max(0, yb) < 1.2 * F or min(HA, ze) - max(0, zb) < 1.2 * F:
            raise Redraw("shared face too small")
        o.addBox(0, 0, 0, LA, WA, HA)
        o.addBox(LA, yb, zb, LB, WB, HB)
        desc = "two blocks %.3gx%.3gx%.3g and %.3gx%.3gx%.3g sharing part of a face (offset y %.3g, z %.3g)" % (LA, WA, HA, LB, WB, HB, yb, zb)
        feats = [F, abs(yb), abs(yb + WB - WA), abs(zb + HB - HA)] + ([abs(zb)] if zb else [])
    elif v == 1:  # cylinder through a box, protruding (or flush), or half-buried along a face
        R = U(rng, 0.6, 0.9) * F
        L, W = 2 * R + U(rng, 2.2, 3.2) * F, U(rng, 0.25, 0.35)
        H = 2 * R + U(rng, 2.2, 2.8) * F
        mode = rng.choice(["through", "flush", "surface"])
        xc = U(rng, R + F, L - R - F)
        if mode == "surface":
            zc = H - U(rng, 0.3, 0.7) * R
        else:
            zc = U(rng, R + F, H - R - F)
        ext = U(rng, 1.0, 2.0) * F
        y0 = -ext
        y1 = W if mode == "flush" else W + ext
        o.addBox(0, 0, 0, L, W, H)
        o.addCylinder(xc, y0, zc, 0, y1 - y0, 0, R)
        desc = "block %.3gx%.3gx%.3g with a cylinder R %.3g through it (%s)" % (L, W, H, R, mode)
        feats = [F, 2 * R, ext] + ([H - zc, R - (H - zc)] if mode == "surface" else [])
    elif v == 2:  # sphere partly inside a box: through a face, an edge or a corner
        R = U(rng, 1.3, 1.6) * F
        where = rng.choice(["face", "edge", "corner"])
        out_d = U(rng, 0.45, 0.55) * R  # how far the centre sits inside each face it crosses
        c = [U(rng, 0.8, 1.2) * F for _ in range(4)]  # clearance to the faces it does not cross
        # x: crossed at x = L for edge/corner; y: crossed at y = W for corner; z: crossed at z = H
        L = R + out_d + c[0] if where != "face" else 2 * R + c[0] + c[1]
        W = R + out_d + c[1] if where == "corner" else 2 * R + c[1] + c[2]
        H = R + out_d + c[3]
        cx = L - out_d if where != "face" else R + c[0]
        cy = W - out_d if where == "corner" else R + c[1]
        cz = H - out_d
        o.addBox(0, 0, 0, L, W, H)
        o.addSphere(cx, cy, cz, R)
        desc = "block %.3gx%.3gx%.3g and a sphere R %.3g sticking out through a %s" % (L, W, H, R, where)
        feats = [out_d, R - out_d] + c
    elif v == 3:  # laminate: three stacked plates with different footprints
        t = [U(rng, 1.0, 1.6) * F for _ in range(3)]
        L0, W0 = U(rng, 0.35, 0.5), U(rng, 0.3, 0.45)
        z, feats = 0.0, [F] + t
        x0, y0, L, W = 0.0, 0.0, L0, W0
        for i in range(3):
            o.addBox(x0, y0, z, L, W, t[i])
            z += t[i]
            if i < 2:
                # next footprint: in x one end set back (or flush), in y shifted (in or out) or flush
                sx = rng.choice([0.0, U(rng, 1.0, 1.5) * F])
                if rng.random() < 0.5:
                    nx0, nL = x0 + sx, L - sx
                else:
                    nx0, nL = x0, L - sx
                sy = rng.choice([0.0, U(rng, 1.0, 1.5) * F, -U(rng, 1.0, 1.5) * F])
                ny0, nW = y0 + sy, W
                if nL < 2 * F or nW < 2 * F:
                    raise Redraw("layer too small")
                x0, y0, L, W = nx0, ny0, nL, nW
        desc = "laminate of three plates (%.3g/%.3g/%.3g thick), staggered footprints from %.3gx%.3g" % (t[0], t[1], t[2], L0, W0)
    else:  # block with flush cylindrical inserts (top face, optionally side face)
        L, W, H = U(rng, 0.35, 0.5), U(rng, 0.3, 0.42), U(rng, 0.22, 0.32)
        ri, di = U(rng, 0.6, 1.0) * F, U(rng, 0.4, 0.8) * H
        (xi, yi, _), = place_discs(rng, [ri], 0, L, 0, W, F)
        o.addBox(0, 0, 0, L, W, H)
        o.addCylinder(xi, yi, H - di, 0, 0, di, ri)
        side = rng.random() < 0.5
        feats = [F, 2 * ri, H - di]
        rs = U(rng, 0.6, 0.9) * F
        if side:
            ds = U(rng, 0.3, 0.5) * L
            zs = U(rng, rs + F, H - rs - F)
            ys = U(rng, rs + F, W - rs - F)
            if H - di < zs + rs + F and abs(ys - yi) < ri + rs + F and ds > xi - ri - F:
                side = False
            else:
                o.addCylinder(0, ys, zs, ds, 0, 0, rs)
                feats += [2 * rs]
        desc = "block %.3gx%.3gx%.3g with a flush cylindrical insert R %.3g, %.3g deep%s" % (
            L, W, H, ri, di, " and a flush side insert" if side else "")
    vols = _fragment_all(gmsh)
    if len(vols) < 2:
        raise Redraw("fragment gave %d volumes" % len(vols))
    groups = _tag_assembly(gmsh) if physical else []
    return {"desc": desc + (", physical groups per body/surface" if physical else ", no physical groups"),
            "feature": min(feats), "groups": groups, "volumes": len(vols)}


# ================================================================= internal_surface

def _rect_surface(gmsh, cx, cy, cz, a, b, rx=0.0, ry=0.0, rz=0.0):
    """A rectangle a x b centred at (cx, cy, cz), first in the xy-plane, rotated about x, y, z."""
    o = gmsh.model.occ
    s = o.addRectangle(-a / 2, -b / 2, 0, a, b)
    if rx:
        o.rotate([(2, s)], 0, 0, 0, 1, 0, 0, rx)
    if ry:
        o.rotate([(2, s)], 0, 0, 0, 0, 1, 0, ry)
    if rz:
        o.rotate([(2, s)], 0, 0, 0, 0, 0, 1, rz)
    o.translate([(2, s)], cx, cy, cz)
    return s


def _arc_surface(gmsh, xc, yc, Rc, a0, a1, z0, z1):
    """Cylindrical patch: arc of radius Rc about (xc, yc) from angle a0 to a1, from z0 to z1."""
    o = gmsh.model.occ
    am = (a0 + a1) / 2
    pa = o.addPoint(xc + Rc * math.cos(a0), yc + Rc * math.sin(a0), z0)
    pm = o.addPoint(xc + Rc * math.cos(am), yc + Rc * math.sin(am), z0)
    pb = o.addPoint(xc + Rc * math.cos(a1), yc + Rc * math.sin(a1), z0)
    c = o.addPoint(xc, yc, z0)
    arcs = [o.addCircleArc(pa, c, pm), o.addCircleArc(pm, c, pb)]
    out = o.extrude([(1, a) for a in arcs], 0, 0, z1 - z0)
    return [t for d, t in out if d == 2]


def _tag_internal(gmsh, box_like, baffles):
    """Physical volume 'fluid' (every volume), surfaces 'inlet' (x = xmin plane), 'outlet'
    (x = xmax plane), 'walls' (the other boundary faces) and 'baffle' (the internal surfaces)."""
    o = gmsh.model.occ
    o.synchronize()
    vols = [t for d, t in gmsh.model.getEntities(3)]
    bnd = boundary_surfaces(gmsh, vols)
    xmin, xmax = box_like
    internal = set()
    for v in vols:
        for d, s in gmsh.model.getBoundary([(3, v)], oriented=False):
            if abs(s) not in bnd:
                internal.add(abs(s))
        for d, s in gmsh.model.mesh.getEmbedded(3, v):
            if d == 2:
                internal.add(s)
    inlet = [s for s in bnd if on_plane(gmsh, s, 0, xmin, 1e-4)]
    outlet = [s for s in bnd if on_plane(gmsh, s, 0, xmax, 1e-4)]
    walls = [s for s in bnd if s not in inlet and s not in outlet]
    groups = [add_group(gmsh, 3, vols, "fluid"), add_group(gmsh, 2, inlet, "inlet"), add_group(gmsh, 2, outlet, "outlet"),
              add_group(gmsh, 2, walls, "walls"), add_group(gmsh, 2, sorted(internal), "baffle")]
    if not internal:
        raise Redraw("no internal surface survived the fragment")
    return [g for g in groups if g], len(internal)


def internal_surface(rng, gmsh, k):
    o = gmsh.model.occ
    v = k % 7
    F = U(rng, 0.08, 0.11)
    L, W, H = U(rng, 0.4, 0.55), U(rng, 0.28, 0.4), U(rng, 0.22, 0.32)
    box = True
    surfs = []
    if v == 0:  # flat dividing plate (cuts the box in two), optionally tilted
        th = math.radians(U(rng, -20, 20)) if rng.random() < 0.6 else 0.0
        span = abs(math.tan(th)) * W
        a = U(rng, F + span / 2, L - F - span / 2) if L - 2 * F - span > 0 else None
        if a is None:
            raise Redraw("tilted plate does not fit")
        o.addBox(0, 0, 0, L, W, H)
        surfs.append(_rect_surface(gmsh, a, W / 2, H / 2, H + 0.2, 2 * W, rx=0, ry=math.pi / 2, rz=th))
        desc = "duct %.3gx%.3gx%.3g divided by a plate at x %.3g (tilt %.0f deg)" % (L, W, H, a, math.degrees(th))
        feats = [F, a - span / 2, L - a - span / 2]
    elif v == 1:  # curved dividing surface (cylindrical, cuts the box completely)
        sag = U(rng, 0.4, 1.2) * F  # sagitta of the arc over the box width
        Rc = (W * W / 4 + sag * sag) / (2 * sag)
        xa = U(rng, F + sag, L - F)  # apex (at y = W/2)
        if (W / 2 + 0.05) >= Rc:
            raise Redraw("arc too curved to leave the box")
        xc, yc = xa - Rc, W / 2
        half = math.asin((W / 2 + 0.05) / Rc)
        o.addBox(0, 0, 0, L, W, H)
        surfs += _arc_surface(gmsh, xc, yc, Rc, -half, half, -0.1, H + 0.1)
        desc = "duct %.3gx%.3gx%.3g divided by a cylindrical plate R %.3g (sagitta %.3g)" % (L, W, H, Rc, sag)
        feats = [F, xa - sag, L - xa]
    elif v == 2:  # embedded plate with free edges all round, slightly tilted
        a, b = U(rng, 0.35, 0.6) * L, U(rng, 0.35, 0.6) * W
        m = F + 0.2 * max(a, b) * 0.35
        cx, cy, cz = U(rng, a / 2 + m, L - a / 2 - m), U(rng, b / 2 + m, W - b / 2 - m), U(rng, 0.35, 0.65) * H
        rx, ry = math.radians(U(rng, -12, 12)), math.radians(U(rng, -12, 12))
        if min(cz, H - cz) - 0.5 * max(a, b) * math.sin(max(abs(rx), abs(ry))) < F:
            rx = ry = 0.0
        o.addBox(0, 0, 0, L, W, H)
        surfs.append(_rect_surface(gmsh, cx, cy, cz, a, b, rx, ry))
        desc = "box %.3gx%.3gx%.3g with an embedded %.3gx%.3g plate (free edges), tilt %.0f/%.0f deg" % (
            L, W, H, a, b, math.degrees(rx), math.degrees(ry))
        feats = [F, min(cz, H - cz) - 0.5 * max(a, b) * math.sin(max(abs(rx), abs(ry))), a, b]
    elif v == 3:  # embedded tilted disc, in a box or a cylinder
        tilt = math.radians(U(rng, 0, 35))
        cyl = rng.random() < 0.5
        if cyl:
            Rv = U(rng, 0.2, 0.26)
            R = U(rng, 1.2 * F, Rv - F)
            o.addCylinder(0, 0, 0, L, 0, 0, Rv)
            c = (U(rng, R * math.sin(tilt) + F, L - R * math.sin(tilt) - F), 0.0, 0.0)
            box = False
        else:
            L, W, H = U(rng, 0.3, 0.4), U(rng, 0.36, 0.45), U(rng, 0.38, 0.45)
            g = 0.8 * F
            Rmax = min((H / 2 - g) / math.cos(tilt), W / 2 - g, (L / 2 - g) / max(math.sin(tilt), 1e-9))
            if Rmax < 1.0 * F:
                raise Redraw("no room for the disc")
            R = U(rng, 1.0 * F, Rmax)
            o.addBox(0, 0, 0, L, W, H)
            c = (L / 2, W / 2, H / 2)
        d = o.addDisk(0, 0, 0, R, R)
        o.rotate([(2, d)], 0, 0, 0, 0, 1, 0, math.pi / 2 - tilt)  # near-normal to x (across the flow)
        o.translate([(2, d)], *c)
        surfs.append(d)
        desc = "%s with an embedded disc R %.3g tilted %.0f deg (free circular edge)" % (
            "pipe R %.3g L %.3g" % (Rv, L) if cyl else "box %.3gx%.3gx%.3g" % (L, W, H), R, math.degrees(tilt))
        feats = [0.8 * F, R]
    elif v == 4:  # fin standing on the floor: bottom edge on the wall, three free edges
        hf = U(rng, 0.4, 0.7) * H
        lf = U(rng, 0.3, 0.6) * L
        xf = U(rng, F + lf / 2, L - F - lf / 2)
        yf = U(rng, F, W - F)
        o.addBox(0, 0, 0, L, W, H)
        s = o.addRectangle(-lf / 2, 0, 0, lf, hf)
        o.rotate([(2, s)], 0, 0, 0, 1, 0, 0, math.pi / 2)  # into the xz-plane, z from 0 to hf
        o.translate([(2, s)], xf, yf, 0)
        surfs.append(s)
        desc = "box %.3gx%.3gx%.3g with a fin %.3gx%.3g standing on the floor (three free edges)" % (L, W, H, lf, hf)
        feats = [F, hf, H - hf, lf, yf, W - yf]
    elif v == 5:  # curved fin on the floor (cylindrical patch, free curved top edge and ends)
        hf = U(rng, 0.4, 0.7) * H
        Rc = U(rng, 0.3, 0.5) * L
        xc, yc = U(rng, 0.3, 0.7) * L, U(rng, -0.2, 0.3) * W
        a0 = math.radians(U(rng, 20, 50))
        a1 = a0 + math.radians(U(rng, 40, 90))
        pts = [(xc + Rc * math.cos(a), yc + Rc * math.sin(a)) for a in (a0, (a0 + a1) / 2, a1)]
        if not all(F < x < L - F and F < y < W - F for x, y in pts):
            raise Redraw("curved fin leaves the box")
        o.addBox(0, 0, 0, L, W, H)
        surfs += _arc_surface(gmsh, xc, yc, Rc, a0, a1, 0.0, hf)
        desc = "box %.3gx%.3gx%.3g with a curved fin (R %.3g, %.0f deg, height %.3g) standing on the floor" % (
            L, W, H, Rc, math.degrees(a1 - a0), hf)
        feats = [F, hf, H - hf]
    else:  # pipe with an orifice ring (outer edge on the wall, inner edge free) and a splitter plate
        Rv = U(rng, 0.15, 0.22)
        o.addCylinder(0, 0, 0, L, 0, 0, Rv)
        box = False
        ri = U(rng, 0.4, 0.7) * Rv
        xo = U(rng, 0.3, 0.5) * L
        ring = o.addPlaneSurface([circle_loop(gmsh, 0, 0, Rv + 0.05), circle_loop(gmsh, 0, 0, ri)])
        o.rotate([(2, ring)], 0, 0, 0, 0, 1, 0, math.pi / 2)
        o.translate([(2, ring)], xo, 0, 0)
        surfs.append(ring)
        split = rng.random() < 0.6
        if split:
            ls = U(rng, 0.25, 0.4) * L
            xs = U(rng, xo + F, L - ls - F) if L - ls - F > xo + F else None
            if xs is not None:
                surfs.append(_rect_surface(gmsh, xs + ls / 2, 0, 0, ls, 2 * Rv + 0.1, rx=math.pi / 2))
            else:
                split = False
        desc = "pipe R %.3g L %.3g with an orifice ring (d %.3g, inner edge free)%s" % (
            Rv, L, 2 * ri, " and a splitter plate (wall to wall, free ends)" if split else "")
        feats = [F, ri, Rv - ri, xo]
    ents = o.getEntities(3)
    o.fragment(ents, [(2, s) for s in surfs])
    remove_dangling(gmsh)
    groups, nint = _tag_internal(gmsh, (0.0, L), surfs)
    return {"desc": desc, "feature": min(feats), "groups": groups, "volumes": len(volumes(gmsh)), "internalSurfaces": nint}


# ================================================================= sliced

def sliced(rng, gmsh, k):
    o = gmsh.model.occ
    v = k % 5
    mode = k % 3  # 0: a physical volume per piece; 1: no physical groups; 2: one physical volume
    F = U(rng, 0.08, 0.11)
    planes = []
    if v == 0:  # cylinder sliced across the axis (and along it)
        R, Lc = U(rng, 0.12, 0.2), U(rng, 0.4, 0.6)
        o.addCylinder(0, 0, 0, 0, 0, Lc, R)
        n = rng.randint(1, 2)
        zs = sorted(U(rng, F, Lc - F) for _ in range(n))
        if n == 2 and zs[1] - zs[0] < F:
            raise Redraw("slices too close")
        for z in zs:
            planes.append(_rect_surface(gmsh, 0, 0, z, 1, 1))
        axial = rng.random() < 0.5
        if axial:
            planes.append(_rect_surface(gmsh, 0, 0, Lc / 2, 1, Lc + 0.2, rx=math.pi / 2, rz=U(rng, 0, math.pi)))
        desc = "cylinder R %.3g L %.3g sliced by %d cross plane(s)%s" % (R, Lc, n, " and an axial plane" if axial else "")
        feats = [F, 2 * R] + zs + [Lc - zs[-1]] + ([zs[1] - zs[0]] if n == 2 else [])
    elif v == 1:  # block with a through hole, sliced by planes through the hole
        r = U(rng, 0.8, 1.1) * F
        L, W, H = 2 * r + U(rng, 2.2, 3.0) * F, 2 * r + U(rng, 2.2, 3.0) * F, U(rng, 0.12, 0.2)
        xh, yh = U(rng, r + F, L - r - F), U(rng, r + F, W - r - F)
        cut(gmsh, o.addBox(0, 0, 0, L, W, H), [o.addCylinder(xh, yh, -0.1, 0, 0, H + 0.2, r)])
        # each plane through the hole's axis or offset from it by 0.3-0.45 r
        dx, dy = [rng.choice([0.0, 1.0]) * rng.choice([-1, 1]) * U(rng, 0.3, 0.45) * r for _ in range(2)]
        planes.append(_rect_surface(gmsh, xh + dx, W / 2, H / 2, H + 0.2, W + 0.2, ry=math.pi / 2))
        planes.append(_rect_surface(gmsh, L / 2, yh + dy, H / 2, L + 0.2, H + 0.2, rx=math.pi / 2))
        desc = "block %.3gx%.3gx%.3g with a hole d %.3g sliced by two planes through the hole" % (L, W, H, 2 * r)
        feats = [F, r - abs(dx), r - abs(dy), H]
    elif v == 2:  # dome (hemisphere) sliced by vertical planes through its axis (pieces meet on the axis)
        R = U(rng, 0.18, 0.26)
        intersect(gmsh, o.addSphere(0, 0, 0, R), [o.addBox(-R - 0.1, -R - 0.1, 0, 2 * R + 0.2, 2 * R + 0.2, R + 0.1)])
        n = rng.randint(1, 3)
        a0 = U(rng, 0, math.pi / n)
        for i in range(n):
            planes.append(_rect_surface(gmsh, 0, 0, R / 2, 2 * R + 0.2, R + 0.3, rx=math.pi / 2, rz=a0 + math.pi * i / n))
        horiz = rng.random() < 0.5
        zh = U(rng, 0.35, 0.6) * R
        if horiz:
            planes.append(_rect_surface(gmsh, 0, 0, zh, 2 * R + 0.2, 2 * R + 0.2))
        desc = "dome R %.3g sliced by %d vertical plane(s) through its axis%s" % (R, n, " and a horizontal one" if horiz else "")
        feats = [F, R * math.sin(math.pi / n / 2) if n > 1 else R] + ([zh, R - zh] if horiz else [])
    elif v == 3:  # L-bracket sliced by the planes continuing its re-entrant faces
        T1, T2 = U(rng, 1.0, 1.6) * F, U(rng, 1.0, 1.6) * F
        Lb, Hu, W = U(rng, 0.35, 0.5), U(rng, 0.3, 0.45), U(rng, 0.22, 0.35)
        fuse(gmsh, o.addBox(0, 0, 0, Lb, W, T1), [o.addBox(0, 0, 0, T2, W, Hu)])
        planes.append(_rect_surface(gmsh, T2, W / 2, T1 / 2, T1 + 0.2, W + 0.2, ry=math.pi / 2))
        both = rng.random() < 0.5
        if both:
            planes.append(_rect_surface(gmsh, T2 / 2, W / 2, T1, T2 + 0.2, W + 0.2))
        desc = "L-bracket %.3gx%.3gx%.3g (walls %.3g/%.3g) sliced at its re-entrant edge by %d plane(s)" % (Lb, W, Hu, T1, T2, 1 + both)
        feats = [F, T1, T2]
    else:  # tube sliced by an oblique plane and an axial plane
        R, Lt = U(rng, 0.13, 0.2), U(rng, 0.4, 0.55)
        t = U(rng, 1.0, 1.4) * F
        cut(gmsh, o.addCylinder(0, 0, 0, 0, 0, Lt, R), [o.addCylinder(0, 0, -0.1, 0, 0, Lt + 0.2, R - t)])
        tilt = math.radians(U(rng, 15, 40))
        zc = U(rng, 0.4, 0.6) * Lt
        if R * math.tan(tilt) > min(zc, Lt - zc) - F:
            raise Redraw("oblique slice leaves the tube")
        planes.append(_rect_surface(gmsh, 0, 0, zc, 2 * R + 0.4, 2 * R + 0.4, rx=tilt))
        if rng.random() < 0.5:
            planes.append(_rect_surface(gmsh, 0, 0, Lt / 2, 2 * R + 0.4, Lt + 0.2, rx=math.pi / 2, rz=U(rng, 0, math.pi)))
        desc = "tube R %.3g L %.3g wall %.3g sliced by an oblique plane (%.0f deg)%s" % (R, Lt, t, math.degrees(tilt), " and an axial plane" if len(planes) > 1 else "")
        feats = [F, t, zc - R * math.tan(tilt), Lt - zc - R * math.tan(tilt)]
    ents = o.getEntities(3)
    o.fragment(ents, [(2, s) for s in planes])
    remove_dangling(gmsh)
    vols = volumes(gmsh)
    if len(vols) < 2:
        raise Redraw("slicing gave %d volumes" % len(vols))
    for v_ in vols:
        if gmsh.model.mesh.getEmbedded(3, v_):
            raise Redraw("a slicing plane does not cut through")
    groups = []
    if mode == 0:
        bnd = boundary_surfaces(gmsh, vols)
        for i, v_ in enumerate(vols):
            groups.append(add_group(gmsh, 3, [v_], "piece%d" % i))
        groups.append(add_group(gmsh, 2, sorted(bnd), "walls"))
    elif mode == 2:
        groups.append(add_group(gmsh, 3, vols, "solid"))
        groups.append(add_group(gmsh, 2, sorted(boundary_surfaces(gmsh, vols)), "walls"))
    label = {0: "a physical volume per piece", 1: "no physical groups", 2: "one physical volume, slices untagged"}[mode]
    return {"desc": "%s, %d pieces, %s" % (desc, len(vols), label), "feature": min(feats),
            "groups": [g for g in groups if g], "volumes": len(vols)}


# ================================================================= registry

CLASSES = {
    "boolean": (boolean, 10),
    "fillet_chamfer": (fillet_chamfer, 10),
    "plate": (plate, 10),
    "revolved": (revolved, 10),
    "swept": (swept, 10),
    "thin_wall": (thin_wall, 10),
    "fragments": (fragments, 10),
    "internal_surface": (internal_surface, 10),
    "sliced": (sliced, 10),
}

BASE_SEED = 17


def part_ids():
    return ["%s_%d" % (c, k) for c, (_, n) in CLASSES.items() for k in range(n)]


def split_id(part_id):
    cls, k = part_id.rsplit("_", 1)
    return cls, int(k)


def total_volume(gmsh):
    return sum(gmsh.model.occ.getMass(3, v) for v in volumes(gmsh))


def sliver(gmsh, feature):
    """OpenCASCADE output far below the part's own scale (a curve shorter than feature / 20, a
    face smaller than feature^2 / 100: a chamfer eating a face, a near-tangent boolean) is not a
    CAD part but a modelling accident: redraw. Degenerate (zero-length) edges are allowed."""
    o = gmsh.model.occ
    for d, c in gmsh.model.getEntities(1):
        L = o.getMass(1, c)
        if 1e-12 < L < 0.05 * feature:
            raise Redraw("sliver curve %d, length %.2g" % (c, L))
    for d, s in gmsh.model.getEntities(2):
        A = abs(o.getMass(2, s))
        if A < 0.01 * feature * feature:
            raise Redraw("sliver surface %d, area %.2g" % (s, A))


def build_part(gmsh, part_id, seed=BASE_SEED, attempt=0, log=None):
    """Builds part `part_id` in a fresh Gmsh model from attempt `attempt` on; a draw that fails
    (Redraw, an OCC error, or over the mesh budget) is followed by the next attempt's draw.
    Returns the metadata (with 'attempt', 'seed', 'redraws': the failed draws and why)."""
    cls, k = split_id(part_id)
    fn = CLASSES[cls][0]
    redraws = []
    for a in range(attempt, MAX_ATTEMPTS):
        gmsh.clear()
        gmsh.model.add(part_id)
        rng = random.Random("%d:%s:%d" % (seed, part_id, a))
        try:
            meta = fn(rng, gmsh, k)
            gmsh.model.occ.synchronize()
            if not gmsh.model.getEntities(3):
                raise Redraw("no volume")
            V = total_volume(gmsh)
            if not V > 0:
                raise Redraw("zero volume")
            sliver(gmsh, meta["feature"])
            est = TETS_PER_H3 * V / sizes(meta["feature"])[-1] ** 3
            if est > ESTIMATE_LIMIT:
                raise Redraw("estimated finest mesh %.0f tets > %d (feature %.3g, volume %.3g)" % (est, ESTIMATE_LIMIT, meta["feature"], V))
        except Exception as e:  # Redraw or an OpenCASCADE failure
            redraws.append("attempt %d: %s" % (a, str(e).strip().splitlines()[0][:200] if str(e).strip() else type(e).__name__))
            continue
        meta.update({"class": cls, "part": part_id, "k": k, "seed": seed, "attempt": a, "redraws": redraws,
                     "volume": V, "estimatedFinestTets": int(est), "sizes": sizes(meta["feature"]),
                     "bbox": list(gmsh.model.getBoundingBox(-1, -1))})
        return meta
    raise RuntimeError("%s: no valid draw in attempts %d-%d: %s" % (part_id, attempt, MAX_ATTEMPTS - 1, "; ".join(redraws)))
