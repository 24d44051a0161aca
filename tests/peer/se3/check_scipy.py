"""Peer check of common/se3 against scipy.spatial.transform.Rotation.

T(X) must equal Rotation.from_euler('XYZ', ...).as_matrix(), and vec_XYZ must
return the same branch as Rotation.as_euler('XYZ'): ϑ ∈ [−π/2, π/2] and, at
gimbal lock, ψ = 0 with φ carrying the combined angle. scipy declares the
lock when |ϑ ∓ π/2| ≲ 1e-7, se3 only when |cos ϑ| < 1e-12 (it keeps the split
while it is still well defined), so in between only the rotation is compared.
Fixed seed; usage: check_scipy.py PATH/TO/se3_peer_tool. Exit 77 if scipy is
missing.
"""
import math
import subprocess
import sys
import warnings

try:
    import numpy as np
    from scipy.spatial.transform import Rotation
except ImportError as e:  # pragma: no cover
    print(f"skipped: scipy not available ({e}); run scripts/setup")
    sys.exit(77)

warnings.filterwarnings("ignore", message="Gimbal lock detected")
TOOL = sys.argv[1]
rng = np.random.default_rng(20261213)
failures = []


def run(lines):
    res = subprocess.run([TOOL], input="\n".join(lines) + "\n", capture_output=True,
                         text=True, check=True)
    return [np.array([float(x) for x in ln.split()]) for ln in res.stdout.splitlines()]


def fmt(v):
    return " ".join(repr(float(x)) for x in np.ravel(v))


def ang_diff(a, b):
    return np.abs((np.asarray(a) - np.asarray(b) + np.pi) % (2 * np.pi) - np.pi)


def check(name, ok, detail):
    if not ok:
        failures.append(f"{name}: {detail}")


# 1. T(X): random angles over several turns, and exactly at the lock.
angles = rng.uniform(-7.0, 7.0, size=(2000, 3))
angles[::10, 1] = np.pi / 2
angles[5::10, 1] = -np.pi / 2
out = run([f"E {fmt(a)}" for a in angles])
want = Rotation.from_euler("XYZ", angles).as_matrix()
err = max(np.max(np.abs(o - w.ravel())) for o, w in zip(out, want))
check("T(X) vs from_euler('XYZ')", err < 1e-15, f"max |ΔR| {err:.3g}")
print(f"T(X) vs scipy from_euler('XYZ'): {len(angles)} samples, max |ΔR| {err:.3g}")

# 2. vec_XYZ: uniformly random rotations, rotations at the lock, and rotations
#    approaching it from far outside scipy's band to inside se3's.
mats = list(Rotation.random(3000, random_state=7).as_matrix())
offsets = [0.0, 1e-15, 1e-14, 1e-9, 1e-8, 1e-6, 1e-5, 1e-3, 0.1]
for off in offsets:
    for sgn in (1.0, -1.0):
        e = np.column_stack([rng.uniform(-np.pi, np.pi, 100),
                             np.full(100, sgn * (np.pi / 2 - off)),
                             rng.uniform(-np.pi, np.pi, 100)])
        mats.extend(Rotation.from_euler("XYZ", e).as_matrix())
mats = np.array(mats)
out = np.array(run([f"V {fmt(m)}" for m in mats]))
want = Rotation.from_matrix(mats).as_euler("XYZ")
n_exact = n_band = 0
worst_exact = worst_band = worst_back_se3 = worst_back_scipy = 0.0
for m, o, w in zip(mats, out, want):
    c = math.hypot(m[1, 2], m[2, 2])
    back = Rotation.from_euler("XYZ", o).as_matrix()
    rerr = np.max(np.abs(back - m))
    worst_back_se3 = max(worst_back_se3, rerr)
    worst_back_scipy = max(worst_back_scipy,
                           np.max(np.abs(Rotation.from_euler("XYZ", w).as_matrix() - m)))
    # Away from the lock the decomposition's conditioning is 1/cos ϑ.
    check("vec_XYZ maps back to R", rerr < 1e-14 + 2 * c * (c < 1e-12),
          f"R={fmt(m)} got {fmt(o)} |ΔR| {rerr:.3g}")
    check("ϑ range", -np.pi / 2 <= o[1] <= np.pi / 2, f"got {fmt(o)}")
    check("φ, ψ range", all(-np.pi < x <= np.pi for x in (o[0], o[2])), f"got {fmt(o)}")
    if 1e-6 < c or c < 1e-13:  # both sides on the same side of their lock test
        n_exact += 1
        d = float(np.max(ang_diff(o, w)))
        # φ and ψ alone are conditioned like 1/cos ϑ (only φ ± ψ is well
        # defined near the lock); scipy's own lock answer is ~1e-10 accurate.
        tol = 1e-12 + 1e-15 / c if c > 1e-6 else 1e-9
        worst_exact = max(worst_exact, d)
        check("vec_XYZ vs as_euler('XYZ')", d < tol, f"R={fmt(m)} se3 {fmt(o)} scipy {fmt(w)}")
        if c < 1e-13:
            check("lock: ψ = 0", o[2] == 0.0, f"got {fmt(o)}")
    else:
        n_band += 1
        worst_band = max(worst_band, rerr)
print(f"vec_XYZ vs scipy as_euler('XYZ'): {n_exact} samples compared angle by angle "
      f"(max |Δangle| {worst_exact:.3g}), {n_band} in scipy's lock band compared as rotations "
      f"(max |ΔR| {worst_band:.3g}); angles mapped back to R: se3 max |ΔR| "
      f"{worst_back_se3:.3g}, scipy {worst_back_scipy:.3g}")

# 3. Pose composition against scipy rotations and numpy translations.
a = np.column_stack([rng.uniform(-1, 1, (500, 3)), rng.uniform(-np.pi, np.pi, (500, 3))])
b = np.column_stack([rng.uniform(-1, 1, (500, 3)), rng.uniform(-np.pi, np.pi, (500, 3))])
out = run([f"C {fmt(x)} {fmt(y)}" for x, y in zip(a, b)])
ra = Rotation.from_euler("XYZ", a[:, 3:])
rb = Rotation.from_euler("XYZ", b[:, 3:])
p = a[:, :3] + ra.apply(b[:, :3])
e = (ra * rb).as_euler("XYZ")
worst = 0.0
for o, pw, ew in zip(out, p, e):
    d = max(float(np.max(np.abs(o[:3] - pw))), float(np.max(ang_diff(o[3:], ew))))
    worst = max(worst, d)
check("pose compose vs scipy", worst < 1e-11, f"max diff {worst:.3g}")
print(f"se3_pose_compose vs scipy: {len(a)} samples, max diff {worst:.3g}")

if failures:
    print(f"{len(failures)} failures; first ones:")
    for f in failures[:10]:
        print("  " + f)
    sys.exit(1)
print("peer_se3_scipy: all checks passed")
