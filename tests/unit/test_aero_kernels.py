"""aeroshell.aero.kernels against the plain numpy implementation and direct per-face sums."""

import numpy as np
from aeroshell.aero import flow, kernels, numpy_ref
from hypothesis import given, settings
from hypothesis import strategies as st


def _random_faces(rng, nf):
    n = rng.normal(size=(nf, 3))
    n /= np.linalg.norm(n, axis=1)[:, None]
    area = rng.uniform(0.01, 1.0, nf)
    r = rng.normal(size=(nf, 3))
    g = np.ascontiguousarray(np.hstack([n, np.cross(r, n)]).T * area[None, :])
    return np.ascontiguousarray(n.T), g


def _random_occlusion(rng, nd, nf):
    ptr = [0]
    idx, frac = [], []
    for _ in range(nd):
        k = int(rng.integers(0, min(nf, 20)))
        i = rng.choice(nf, size=k, replace=False)
        idx.append(i)
        frac.append(rng.choice([0.25, 0.5, 0.75, 1.0], size=k))
        ptr.append(ptr[-1] + k)
    return (np.array(ptr, dtype=np.int64), np.concatenate(idx).astype(np.int64),
            np.concatenate(frac).astype(float))


@given(seed=st.integers(0, 2**31), nf=st.integers(1, 5000), nd=st.integers(1, 12))
@settings(max_examples=25, deadline=None)
def test_newtonian_kernel_equals_numpy(seed, nf, nd):
    rng = np.random.default_rng(seed)
    nt, g = _random_faces(rng, nf)
    dirs = flow.freestream_directions(rng.uniform(-3, 3, nd), rng.uniform(-1.5, 1.5, nd))
    occ = _random_occlusion(rng, nd, nf)
    ki, ks = kernels.newtonian_sums(nt, g, dirs, *occ)
    ni, ns = numpy_ref.newtonian_sums(nt, g, dirs, *occ)
    scale = np.abs(g).sum()
    np.testing.assert_allclose(ki, ni, atol=1e-11 * scale)
    np.testing.assert_allclose(ks, ns, atol=1e-11 * scale)


def test_newtonian_kernel_explicit_loop():
    rng = np.random.default_rng(1)
    nt, g = _random_faces(rng, 300)
    v = flow.freestream_directions([0.4], [0.1])
    ptr = np.array([0, 2], dtype=np.int64)
    idx = np.array([3, 7], dtype=np.int64)
    frac = np.array([0.5, 1.0])
    imp, sh = kernels.newtonian_sums(nt, g, v, ptr, idx, frac)
    exp_i = np.zeros(6)
    exp_s = np.zeros(6)
    hidden = {3: 0.5, 7: 1.0}
    for i in range(300):
        c = nt[:, i] @ v[0]
        gi = g[:, i]
        if c < 0:
            h = hidden.get(i, 0.0)
            exp_i += (1 - h) * c * c * gi
            exp_s += h * gi
        else:
            exp_s += gi
    np.testing.assert_allclose(imp[0], exp_i, atol=1e-12)
    np.testing.assert_allclose(sh[0], exp_s, atol=1e-12)


@given(seed=st.integers(0, 2**31), nf=st.integers(1, 3000))
@settings(max_examples=15, deadline=None)
def test_table_kernel_reproduces_modified_newtonian(seed, nf):
    """A table holding Cp_max min(c,0)^2 plus a constant shadow value gives the same sums."""
    rng = np.random.default_rng(seed)
    nt, g = _random_faces(rng, nf)
    dirs = flow.freestream_directions(rng.uniform(-3, 3, 4), rng.uniform(-1, 1, 4))
    occ = _random_occlusion(rng, 4, nf)
    cpm, cpb = 1.8, -0.02
    c = np.linspace(-1, 1, 20001)
    tab = np.where(c < 0, cpm * c * c, cpb)[None, :]
    cond = np.arange(4, dtype=np.int64)
    out = kernels.table_sums(nt, g, dirs, cond, np.zeros(4, dtype=np.int64), tab,
                             np.full(4, cpb), *occ)
    imp, sh = kernels.newtonian_sums(nt, g, dirs, *occ)
    scale = np.abs(g).sum()
    # the table jumps from ~0 to cpb inside one grid step below c = 0: faces there may differ
    step = 2.0 / (c.size - 1)
    near = np.abs(dirs @ nt) < step  # (4, F)
    bound = 2e-6 * scale + abs(cpb) * (near.astype(float) @ np.abs(g).T).max(axis=1)
    assert np.all(np.abs(out - (cpm * imp + cpb * sh)) <= bound[:, None])


def test_face_cp_table_interpolates_linearly():
    tab = np.linspace(-1, 1, 5)[None, :] * 2.0  # Cp = 2c
    n = np.array([[1.0, 0, 0], [0.6, 0.8, 0], [-0.28, 0.96, 0]])
    cp = kernels.face_cp_table(np.ascontiguousarray(n.T), np.array([1.0, 0, 0]), tab, 0)
    np.testing.assert_allclose(cp, 2 * n[:, 0], atol=1e-12)


def test_sums_do_not_depend_on_the_thread_count():
    """Fixed blocks, added in block order: bit-identical sums with 1 or 2 numba threads, and
    the parallel build equal to the serial one (tolerance: exact, 0 ulp)."""
    import numba

    rng = np.random.default_rng(7)
    nf = 5 * kernels.BLOCK + 123
    nt, g = _random_faces(rng, nf)
    dirs = flow.freestream_directions(rng.uniform(-3, 3, 9), rng.uniform(-1, 1, 9))
    tab = np.stack([np.linspace(-1, 1, 65) ** 3, np.cos(np.linspace(0, 3, 65))])
    cd = np.repeat(np.arange(9, dtype=np.int64), 2)
    cr = np.tile(np.arange(2, dtype=np.int64), 9)
    before = numba.get_num_threads()
    try:
        res = {}
        for threads in sorted({1, min(2, numba.config.NUMBA_NUM_THREADS)}):
            numba.set_num_threads(threads)
            res[threads] = (kernels.newtonian_sums_parallel(nt, g, dirs),
                            kernels.table_sums_parallel(nt, g, dirs, cd, cr, tab))
    finally:
        numba.set_num_threads(before)
    serial = (kernels.newtonian_sums_serial(nt, g, dirs),
              kernels.table_sums_serial(nt, g, dirs, cd, cr, tab))
    for par in res.values():
        for a, b in zip(par, serial, strict=True):
            assert a.shape == b.shape and a.shape[0] in (9, 18)
            np.testing.assert_array_equal(a, b)


def test_large_case_takes_the_parallel_path_and_agrees_with_numpy():
    rng = np.random.default_rng(3)
    nf = 3 * kernels.BLOCK + 5
    nt, g = _random_faces(rng, nf)
    nd = kernels.PARALLEL_MIN // nf + 1
    dirs = flow.freestream_directions(rng.uniform(-3, 3, nd), rng.uniform(-1, 1, nd))
    occ = _random_occlusion(rng, nd, nf)
    assert nf * nd >= kernels.PARALLEL_MIN
    ki, ks = kernels.newtonian_sums(nt, g, dirs, *occ)
    ni, ns = numpy_ref.newtonian_sums(nt, g, dirs, *occ)
    scale = np.abs(g).sum()
    np.testing.assert_allclose(ki, ni, atol=1e-11 * scale)
    np.testing.assert_allclose(ks, ns, atol=1e-11 * scale)
