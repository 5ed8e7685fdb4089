"""The numerical kernel of the monodromy integration, its compile cache and its fallback.

One explicit Runge–Kutta kernel integrates ``dΦ/dψ = A(ψ, Ω) Φ / Ω`` for many
rotor speeds ("lanes") at once, each lane with its own step count. Within a
lane the stage product ``A Y`` of the block form ``A = [[0, I], [−M⁻¹K, −M⁻¹C]]``
is one small matrix product ``(n × 2n) @ (2n × 2n)`` whose innermost loop runs
over the contiguous columns of Φ, so the CPU's SIMD units work along a row of
Φ and no lane is ever padded or duplicated.

The kernel is compiled by numba once per machine (one signature, cached on disk,
see :func:`cache_directory`). Before that compile, :func:`on_compile` hooks are
called once, so a front end can say so. When numba is absent,
``ROTORSTAB_KERNEL=numpy`` is set, or the ``"auto"`` policy finds the work too
small to pay for numba's start-up or meets a cold cache (:data:`POLICIES`), the
same scheme runs as batched numpy over lanes that share a step count
(:func:`integrate_numpy`). numba itself is imported only when the kernel runs.
"""

from __future__ import annotations

import os
import sys
import tempfile
import threading
from pathlib import Path
from typing import Optional

import numpy as np

from rotorstab.analysis import notices

#: Environment variable a user may set to choose the kernel: "numba" (default) or "numpy".
KERNEL_ENV = "ROTORSTAB_KERNEL"
_PACKAGE_DIR = Path(__file__).resolve().parent


def _writable_directory(path: Path) -> bool:
    """True when files can be created in ``path`` (created if missing).

    Probes by creating a file, not by permission bits (root ignores them, and a
    path whose parent is a regular file can never be a directory).
    """
    try:
        path.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=path, prefix=".probe-"):
            pass
        return True
    except OSError:
        return False


def cache_directory(package_dir: Optional[Path] = None, user_dir: Optional[Path] = None,
                    environ: Optional[dict] = None) -> Optional[Path]:
    """Where numba should cache the compiled kernel; None means numba's default.

    Rule (first that applies):

    1. ``NUMBA_CACHE_DIR`` set by the user: respected (returns None, numba reads it).
    2. ``__pycache__`` next to this module is writable (editable or user-owned
       install): numba's default in-tree cache (None).
    3. Otherwise (read-only site-packages): the per-user cache directory
       ``platformdirs.user_cache_dir("rotorstab")/numba`` when writable,
    4. else a directory under the system temporary directory.

    Parameters are for testing: ``package_dir`` replaces this module's
    directory, ``user_dir`` the per-user cache directory, ``environ`` ``os.environ``.

    >>> cache_directory(environ={"NUMBA_CACHE_DIR": "/somewhere"}) is None
    True
    """
    environ = os.environ if environ is None else environ
    if environ.get("NUMBA_CACHE_DIR"):
        return None
    package_dir = _PACKAGE_DIR if package_dir is None else Path(package_dir)
    if _writable_directory(package_dir / "__pycache__"):
        return None
    if user_dir is None:
        try:
            import platformdirs

            user_dir = Path(platformdirs.user_cache_dir("rotorstab")) / "numba"
        except Exception:  # pragma: no cover - platformdirs is a dependency
            user_dir = Path.home() / ".cache" / "rotorstab" / "numba"
    user_dir = Path(user_dir)
    if _writable_directory(user_dir):
        return user_dir
    fallback = Path(tempfile.gettempdir()) / f"rotorstab-numba-{os.getuid() if hasattr(os, 'getuid') else 'user'}"
    return fallback if _writable_directory(fallback) else None


def _configure_cache() -> Optional[Path]:
    """Point numba's cache at :func:`cache_directory` (must run before numba compiles anything here)."""
    chosen = cache_directory()
    if chosen is not None:
        os.environ["NUMBA_CACHE_DIR"] = str(chosen)
        if "numba" in sys.modules:  # numba already imported by someone else: update its config too
            sys.modules["numba"].config.CACHE_DIR = str(chosen)
    return chosen


CACHE_DIRECTORY = _configure_cache()

_kernel_lock = threading.Lock()
_KERNEL = None
_NUMBA_BROKEN = False


def _numba_available() -> bool:
    """numba is a declared dependency; the check keeps a numpy-only install working (cheap: no import)."""
    import importlib.util

    return not _NUMBA_BROKEN and ("numba" in sys.modules or importlib.util.find_spec("numba") is not None)


def _kernel():
    """The numba-compiled kernel, built on first use (numba's import and start-up, ~1 s of CPU,
    are paid only by a process that runs it); None without numba."""
    global _KERNEL, _NUMBA_BROKEN
    if _KERNEL is None and _numba_available():
        with _kernel_lock:
            if _KERNEL is None:
                try:
                    import numba
                except ImportError:  # pragma: no cover - found but not importable: the numpy scheme
                    _NUMBA_BROKEN = True
                    return None
                _KERNEL = numba.njit(cache=True, nogil=True, fastmath={"reassoc", "contract"},
                                     error_model="numpy")(_rk_lanes_py)
    return _KERNEL


def _rk_lanes_py(table, offset, speeds, steps, span, a, b, sample_offset, samples, out, lo, hi):
    """Fixed-step explicit RK for ``dΦ/dψ = A(ψ, Ω) Φ / Ω`` on lanes ``lo … hi−1``.

    table : (nodes, p, n, 2n), ``−[M⁻¹K_j, M⁻¹C_j]`` at each node for the powers Ω^j
        (:func:`combined_table`); lane i reads nodes ``offset[i] + j*s + stage`` for step j.
    speeds (m,) rad/s; steps (m,) steps over ``span`` (rad of azimuth);
    a (s, s), b (s,) the tableau; out (m, 2n, 2n) receives Φ(span/Ω).
    samples (S, 2n, 2n): when it is not empty, Φ at the start of step j of lane
    i goes to ``samples[sample_offset[i] + j]``.

    Inner loops run over contiguous flattened rows (Φ, F, Y and the stage blend
    are stored as 1-D rows of length 4n² or 2n²), so LLVM vectorises them; the
    stage sums take up to four earlier stages per pass and the bottom-row product
    is computed in 2-row × 4-column blocks held in registers over the inner index
    (fewer loads and stores per FMA). The
    indices of the hot loops are unsigned (``np.uint64``), so numba emits no
    negative-index wrap-around in them (measured 24 % faster, bitwise the same).
    """
    n = table.shape[2]
    n2 = 2 * n
    nn = n2 * n2
    half = n * n2
    s = b.shape[0]
    pt = table.shape[1]
    U = np.uint64
    nu = U(n)
    n2u = U(n2)
    nnu = U(nn)
    halfu = U(half)
    store = samples.shape[0] > 0
    a_cnt = np.zeros(s, dtype=np.int64)
    a_idx = np.zeros((s, s), dtype=np.int64)
    for st in range(s):
        for l in range(st):
            if a[st, l] != 0.0:
                a_idx[st, a_cnt[st]] = l
                a_cnt[st] += 1
    b_cnt = 0
    b_idx = np.zeros(s + 1, dtype=np.int64)
    for st in range(s):
        if b[st] != 0.0:
            b_idx[b_cnt] = st
            b_cnt += 1
    phi = np.empty(nn)
    Y = np.empty(nn)
    F = np.empty((s, nn))
    kc = np.empty(half)
    w = np.empty(s)
    flat = table.reshape(table.shape[0], pt, half)
    for i in range(lo, hi):
        om = speeds[i]
        inv = 1.0 / om
        k_steps = steps[i]
        h = span / k_steps
        base = offset[i]
        for x in range(nnu):
            phi[x] = 0.0
        for r in range(n2):
            phi[r * n2 + r] = 1.0
        for j in range(k_steps):
            if store:
                so = sample_offset[i] + j
                for r in range(n2):
                    for c in range(n2):
                        samples[so, r, c] = phi[r * n2 + c]
            for st in range(s):
                cnt = a_cnt[st]
                for li in range(cnt):
                    w[li] = h * a[st, a_idx[st, li]]
                # Y = Φ + Σ w F_l, four terms per pass
                if cnt == 0:
                    for x in range(nnu):
                        Y[x] = phi[x]
                li = 0
                first = True
                while li < cnt:
                    src = phi if first else Y
                    first = False
                    if cnt - li >= 4:
                        l0 = a_idx[st, li]; l1 = a_idx[st, li + 1]; l2 = a_idx[st, li + 2]; l3 = a_idx[st, li + 3]
                        w0 = w[li]; w1 = w[li + 1]; w2 = w[li + 2]; w3 = w[li + 3]
                        for x in range(nnu):
                            Y[x] = src[x] + w0 * F[l0, x] + w1 * F[l1, x] + w2 * F[l2, x] + w3 * F[l3, x]
                        li += 4
                    elif cnt - li >= 2:
                        l0 = a_idx[st, li]; l1 = a_idx[st, li + 1]
                        w0 = w[li]; w1 = w[li + 1]
                        for x in range(nnu):
                            Y[x] = src[x] + w0 * F[l0, x] + w1 * F[l1, x]
                        li += 2
                    else:
                        l0 = a_idx[st, li]
                        w0 = w[li]
                        for x in range(nnu):
                            Y[x] = src[x] + w0 * F[l0, x]
                        li += 1
                node = base + j * s + st
                for x in range(halfu):
                    kc[x] = inv * flat[node, 0, x]
                wp = inv
                for p in range(1, pt):
                    wp *= om
                    for x in range(halfu):
                        kc[x] += wp * flat[node, p, x]
                for x in range(halfu):
                    F[st, x] = Y[halfu + x] * inv
                # bottom rows: F_bot = kc @ Y, two rows and four inner indices per pass
                # bottom rows: F_bot = kc @ Y in 2-row x 4-column register blocks
                r = U(0)
                while r + U(1) < nu:
                    o0 = halfu + r * n2u
                    o1 = o0 + n2u
                    k0 = r * n2u
                    k1 = k0 + n2u
                    c = U(0)
                    while c + U(4) <= n2u:
                        s0 = 0.0; s1 = 0.0; s2 = 0.0; s3 = 0.0
                        t0 = 0.0; t1 = 0.0; t2 = 0.0; t3 = 0.0
                        y = c
                        for q in range(n2u):
                            v0 = Y[y]; v1 = Y[y + U(1)]; v2 = Y[y + U(2)]; v3 = Y[y + U(3)]
                            e = kc[k0 + q]; g = kc[k1 + q]
                            s0 += e * v0; s1 += e * v1; s2 += e * v2; s3 += e * v3
                            t0 += g * v0; t1 += g * v1; t2 += g * v2; t3 += g * v3
                            y += n2u
                        F[st, o0 + c] = s0; F[st, o0 + c + U(1)] = s1; F[st, o0 + c + U(2)] = s2; F[st, o0 + c + U(3)] = s3
                        F[st, o1 + c] = t0; F[st, o1 + c + U(1)] = t1; F[st, o1 + c + U(2)] = t2; F[st, o1 + c + U(3)] = t3
                        c += U(4)
                    while c < n2u:
                        s0 = 0.0; t0 = 0.0
                        y = c
                        for q in range(n2u):
                            v0 = Y[y]
                            s0 += kc[k0 + q] * v0; t0 += kc[k1 + q] * v0
                            y += n2u
                        F[st, o0 + c] = s0; F[st, o1 + c] = t0
                        c += U(1)
                    r += U(2)
                if r < nu:
                    o0 = halfu + r * n2u
                    k0 = r * n2u
                    for c in range(n2u):
                        s0 = 0.0
                        y = c
                        for q in range(n2u):
                            s0 += kc[k0 + q] * Y[y]
                            y += n2u
                        F[st, o0 + c] = s0
            # Φ += h Σ b F, four terms per pass
            li = 0
            while li < b_cnt:
                if b_cnt - li >= 4:
                    l0 = b_idx[li]; l1 = b_idx[li + 1]; l2 = b_idx[li + 2]; l3 = b_idx[li + 3]
                    w0 = h * b[l0]; w1 = h * b[l1]; w2 = h * b[l2]; w3 = h * b[l3]
                    for x in range(nnu):
                        phi[x] += w0 * F[l0, x] + w1 * F[l1, x] + w2 * F[l2, x] + w3 * F[l3, x]
                    li += 4
                else:
                    l0 = b_idx[li]
                    w0 = h * b[l0]
                    for x in range(nnu):
                        phi[x] += w0 * F[l0, x]
                    li += 1
        for r in range(n2):
            for c in range(n2):
                out[i, r, c] = phi[r * n2 + c]


_compile_lock = threading.Lock()
_compiled = False
#: Register ``hook()`` to be called once per process before the kernel is compiled (here or in the
#: background), not when it loads from cache; see :mod:`rotorstab.analysis.notices`.
on_compile = notices.on_compile


def _signature_args(n: int = 2, s: int = 2):
    """Tiny arguments of the one signature the kernel is called with."""
    z4 = np.zeros((2 * s, 1, n, 2 * n))                  # nodes for 2 steps of s stages
    i1 = np.zeros(1, dtype=np.int64)
    return (z4, i1, np.ones(1), i1 + 2, 1.0, np.zeros((s, s)), np.zeros(s), i1.copy(),
            np.empty((0, 2 * n, 2 * n)), np.empty((1, 2 * n, 2 * n)), 0, 0)


def cache_is_warm() -> bool:
    """True when the kernel is compiled in this process or loadable from the on-disk cache."""
    kernel = _kernel()
    if kernel is None or kernel.signatures:
        return True
    try:
        cache = kernel._cache
        index = cache._cache_file._index_path
        return os.path.exists(index)
    except AttributeError:  # pragma: no cover - numba internals moved; assume it is there
        return True


def ensure_compiled() -> None:
    """Load the kernel from cache or compile it (calling the :func:`on_compile` hooks first)."""
    global _compiled
    if _compiled or _kernel() is None:
        return
    with _compile_lock:
        if _compiled:
            return
        if not cache_is_warm():
            _notify()
        _kernel()(*_signature_args())
        _compiled = True


#: Kernel policies: ``"numba"`` compiles on first use when the cache is cold (the library default);
#: ``"numpy"`` always runs the batched numpy scheme; ``"auto"`` (for front ends) runs the numpy scheme
#: while the process's numpy kernels, this call's predicted time included, stay under
#: :data:`NUMBA_START_SECONDS` (numba's import and start-up would cost more than they save: the default
#: 391-speed Floquet sweep takes ~0.35 s in numpy); beyond that it runs numba when its cache is warm
#: and, on a cold cache, the numpy scheme (faster than a compile for one sweep: see
#: benchmarks/bench_first_run.py) while a background process compiles the kernel for the next run.
POLICIES = ("numba", "numpy", "auto")
_policy: Optional[str] = None
_background: Optional[object] = None
#: CPU seconds of numba's import and kernel start-up from a warm cache (≈1 s on the 2-core reference
#: machine, ≈1.4 s on a slower day of the same machine: import 1.0 s, cache load 0.44 s,
#: benchmarks/bench_first_run.py and bench_floquet.py); the "auto" policy's budget for numpy kernels
#: (rent until the rent paid equals the price of buying: numpy until it has cost one start-up).
NUMBA_START_SECONDS = 1.0
#: CPU seconds of the numpy scheme per unit of :func:`kernel_work` (6.5e-9 for the default sweep's
#: 391 lanes on the reference machine, ~7e-8 for single lanes, whose Python overhead dominates).
NUMPY_SECONDS_PER_WORK = 8e-9
_numpy_seconds = 0.0


def set_policy(policy: Optional[str]) -> None:
    """Choose the kernel policy for this process (None: back to the default). ``ROTORSTAB_KERNEL`` wins."""
    global _policy
    if policy is not None and policy not in POLICIES:
        raise ValueError(f"kernel policy must be one of {POLICIES}")
    _policy = policy


def policy() -> str:
    """The policy in force: ``ROTORSTAB_KERNEL`` if set to a known policy, else :func:`set_policy`'s, else
    the front end's (:data:`rotorstab.analysis.notices.front_end_policy`), else numba."""
    env = os.environ.get(KERNEL_ENV, "").lower()
    if env in POLICIES:
        return env
    return _policy or notices.front_end_policy or "numba"


def _notify() -> None:
    notices.compiling()


#: CPU seconds of numpy kernels after which a run counts as long: its background compile starts at once
#: (it may finish in time for the rest of the run). A shorter run starts it when the process exits,
#: so that the compile does not compete with this run's figures and files on a small machine.
LONG_RUN_SECONDS = 5.0
_deferred = False


def compile_in_background(at_exit: bool = False):
    """Start (once per process) a detached, low-priority process that compiles the kernel into the cache.

    With ``at_exit`` it starts when this process exits (``atexit``; forked children leave through
    ``os._exit`` and start none); the notice is given now either way.
    """
    global _background, _deferred
    if _background is not None or not _numba_available():
        return _background
    if at_exit:
        if not _deferred:
            import atexit

            _deferred = True
            _notify()
            atexit.register(compile_in_background)
        return None
    import subprocess

    _notify()
    code = "import os; os.nice(10) if hasattr(os, 'nice') else None; " \
           "from rotorstab.analysis import kernels; kernels.ensure_compiled()"
    _background = subprocess.Popen([sys.executable, "-c", code], stdin=subprocess.DEVNULL,
                                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True,
                                   env={**os.environ, KERNEL_ENV: "numba"})
    return _background


def kernel_work(steps, stages: int, n_dof: int) -> float:
    """The work of one kernel call, ``Σ steps × stages × n³`` (the stage products' FLOPs up to a factor).

    >>> kernel_work([10, 20], 12, 2)
    2880.0
    """
    return float(np.sum(steps)) * stages * n_dof ** 3


def use_numpy_kernel(work: float = float("inf")) -> bool:
    """True when a call of this ``work`` (:func:`kernel_work`) should run the numpy scheme (see :data:`POLICIES`)."""
    if not _numba_available():
        return True
    chosen = policy()
    if chosen == "numpy":
        return True
    if chosen == "auto" and not _compiled:
        if _numpy_seconds + work * NUMPY_SECONDS_PER_WORK < NUMBA_START_SECONDS:
            return True
        if not cache_is_warm():
            compile_in_background(at_exit=_numpy_seconds < LONG_RUN_SECONDS)
            return True
    return False


def _threads() -> int:
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover
        return max(1, os.cpu_count() or 1)


#: Below this many lane-steps a single thread is used (thread start-up would dominate).
_THREAD_WORK = 4000


def combined_table(mk: np.ndarray, mc: np.ndarray) -> np.ndarray:
    """``−[M⁻¹K_j, M⁻¹C_j]`` by node and power j of Ω (zero-padded to the longer), (nodes, p, n, 2n).

    >>> combined_table(np.ones((3, 5, 2, 2)), 2 * np.ones((2, 5, 2, 2))).shape
    (5, 3, 2, 4)
    """
    p = max(mk.shape[0], mc.shape[0])
    nodes, n = mk.shape[1], mk.shape[2]
    table = np.zeros((nodes, p, n, 2 * n))
    table[:, :mk.shape[0], :, :n] = -np.moveaxis(mk, 0, 1)
    table[:, :mc.shape[0], :, n:] = -np.moveaxis(mc, 0, 1)
    return table


def integrate(table, offset, speeds, steps, span, a, b, sample_offset, samples, out) -> None:
    """Run the kernel on all lanes, split over the CPU's cores (threads; the kernel releases the GIL).

    ``table`` is :func:`combined_table`'s; the other arguments are the kernel's (``_rk_lanes_py``).
    """
    m = speeds.shape[0]
    args = (np.ascontiguousarray(table, dtype=float),
            np.ascontiguousarray(offset, dtype=np.int64), np.ascontiguousarray(speeds, dtype=float),
            np.ascontiguousarray(steps, dtype=np.int64), float(span), np.ascontiguousarray(a, dtype=float),
            np.ascontiguousarray(b, dtype=float), np.ascontiguousarray(sample_offset, dtype=np.int64))
    global _numpy_seconds
    if use_numpy_kernel(kernel_work(args[3], args[6].shape[0], table.shape[2])):
        import time

        start = time.process_time()
        integrate_numpy(*args, samples, out)
        _numpy_seconds += time.process_time() - start
        return
    ensure_compiled()
    _rk_lanes = _kernel()
    work = np.cumsum(args[3])
    threads = min(_threads(), m)
    if threads < 2 or work[-1] < _THREAD_WORK:
        _rk_lanes(*args, samples, out, 0, m)
        return
    # Contiguous lane ranges of about equal work.
    cuts = np.searchsorted(work, work[-1] * np.arange(1, threads) / threads)
    bounds = np.concatenate([[0], cuts, [m]]).astype(int)
    workers = [threading.Thread(target=_rk_lanes, args=args + (samples, out, int(lo), int(hi)))
               for lo, hi in zip(bounds[:-1], bounds[1:]) if hi > lo]
    for t in workers:
        t.start()
    for t in workers:
        t.join()


def integrate_numpy(table, offset, speeds, steps, span, a, b, sample_offset, samples, out) -> None:
    """The same scheme in batched numpy: lanes sharing a step count and table advance together.

    Same arguments and results as the numba kernel (to round-off); used when
    numba is unavailable or to avoid a compile on a cold cache.
    """
    n = table.shape[2]
    s = b.shape[0]
    pt = table.shape[1]
    groups = {}
    for i, key in enumerate(zip(steps.tolist(), offset.tolist())):
        groups.setdefault(key, []).append(i)
    for (k_steps, base), lanes in groups.items():
        lanes = np.asarray(lanes)
        om = speeds[lanes]
        inv = 1.0 / om
        weights = inv[:, None] * om[:, None] ** np.arange(pt)[None, :]          # (L, p): Ω^(j−1)
        nodes = np.moveaxis(table[base:base + k_steps * s], 1, 0).reshape(pt, k_steps, s, n, 2 * n)
        out[lanes] = _numpy_lanes(nodes, weights, inv, k_steps, span, a, b, samples, sample_offset[lanes])


def _numpy_lanes(nodes, weights, inv, k_steps, span, a, b, samples, sample_offset):
    """Φ(span/Ω) of L lanes of one step count, in batched numpy; lane l's kernel matrix at a node is
    Σ_r weights[l, r] nodes[r, step, stage] (already divided by Ω_l), and ``inv`` (L,) is 1/Ω_l.

    nodes (R, k_steps, s, n, 2n); samples as the kernel's (lane l's Φ(t_j) to ``samples[sample_offset[l] + j]``
    when it is not empty). Returns (L, 2n, 2n).
    """
    R, _, s, n, n2 = nodes.shape
    nodes = nodes.reshape(R, k_steps, s * n * n2)
    store = samples.shape[0] > 0
    L = inv.size
    h = span / k_steps
    scale = inv[:, None, None]
    phi = np.broadcast_to(np.eye(n2), (L, n2, n2)).copy()
    F = np.empty((s, L, n2, n2))
    rows = F.reshape(s, -1)                     # each stage's slopes as one row: the blends are GEMVs
    blend = h * a
    final = h * b
    for j in range(k_steps):
        if store:
            samples[sample_offset + j] = phi
        # the tables of step j for these lanes, Σ_r w_r T_r, as one GEMM (L, R) @ (R, s·n·2n) per step
        kc = (weights @ nodes[:, j]).reshape(L, s, n, n2)
        for st in range(s):
            if st:
                Y = (blend[st, :st] @ rows[:st]).reshape(L, n2, n2)
                Y += phi
            else:
                Y = phi
            np.multiply(Y[:, n:], scale, out=F[st, :, :n])
            np.matmul(kc[:, st], Y, out=F[st, :, n:])
        phi += (final @ rows).reshape(L, n2, n2)
    return phi


#: Bytes of lane tables :func:`integrate_blend` builds at once for the numba kernel.
BLEND_MEMORY = 16 * 2 ** 20


def integrate_blend(basis, weights, speeds, steps, span, a, b, samples, out) -> None:
    """Lanes of one step count whose tables are blends of one basis (a family of systems).

    Lane l's table at node k (the kernel's ``−[M⁻¹K | M⁻¹C]`` at Ω_l, before its division by Ω_l) is
    Σ_r weights[l, r] basis[r, k]. The numba kernel gets each lane's table (one GEMM per chunk of
    :data:`BLEND_MEMORY` bytes); the numpy scheme (:func:`use_numpy_kernel`) blends them step by step,
    all lanes together.

    Parameters
    ----------
    basis : (R, steps·s, n, 2n), nodes in step-major, stage-minor order over ``span``
    weights : (L, R)
    speeds : (L,) rad/s; steps : int
    samples : (L·steps, 2n, 2n) or empty: lane l's Φ at the start of step j to ``samples[l·steps + j]``
    out : (L, 2n, 2n) receives Φ(span/Ω)

    Examples
    --------
    q̈ + ω² q = 0 as the blend ω² = 1·3 + 1·1 of two stiffness terms; Φ(2π) at Ω = 1 is a rotation by 4π:

    >>> from rotorstab.analysis.monodromy import tableau
    >>> a, b, c, _ = tableau("rk8")
    >>> basis = np.zeros((2, 32 * b.size, 1, 2)); basis[0, ..., 0] = -3.0; basis[1, ..., 0] = -1.0
    >>> out = np.empty((1, 2, 2))
    >>> integrate_blend(basis, np.ones((1, 2)), np.array([1.0]), 32, 2 * np.pi, a, b, np.empty((0, 2, 2)), out)
    >>> bool(np.allclose(out[0], np.eye(2), atol=1e-7))
    True
    """
    global _numpy_seconds
    R, nodes, n, n2 = basis.shape
    L, s = speeds.size, b.shape[0]
    steps = int(steps)
    a = np.ascontiguousarray(a, dtype=float)
    b = np.ascontiguousarray(b, dtype=float)
    if use_numpy_kernel(kernel_work(np.full(L, steps), s, n)):
        import time

        start = time.process_time()
        inv = 1.0 / speeds
        out[...] = _numpy_lanes(basis.reshape(R, steps, s, n, n2), weights * inv[:, None], inv, steps, span,
                                a, b, samples, np.arange(L) * steps)
        _numpy_seconds += time.process_time() - start
        return
    flat = basis.reshape(R, -1)
    chunk = min(L, max(1, int(BLEND_MEMORY // flat[0].nbytes)))
    table = np.empty((chunk, nodes, 1, n, n2))
    for lo in range(0, L, chunk):
        hi = min(L, lo + chunk)
        lanes = hi - lo
        np.matmul(weights[lo:hi], flat, out=table[:lanes].reshape(lanes, -1))
        integrate(table[:lanes].reshape(lanes * nodes, 1, n, n2), np.arange(lanes) * nodes, speeds[lo:hi],
                  np.full(lanes, steps), span, a, b, np.arange(lanes) * steps,
                  samples[lo * steps:hi * steps] if samples.shape[0] else samples, out[lo:hi])


if __name__ == "__main__":  # python -m rotorstab.analysis.kernels: compile (or load) the kernel now
    ensure_compiled()
