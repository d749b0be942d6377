"""The compiled residual kernels (solver/euler/kernels.py) against exact answers: conservation,
exact linear reconstruction, limited face values inside the neighbours' range, numpy's
floating-point semantics (no exception on a zero density) and the array functions' layouts.
Tolerances are round-off: each property is exact in exact arithmetic."""

import numpy as np
import pytest
from helpers.synthetic_passages import plate_cascade

from solver.euler import EulerSettings
from solver.euler.bcs import BoundaryData
from solver.euler.discretisation import Discretisation
from solver.euler.mesh import build_face_mesh
from solver.euler.state import physical_flux, to_conservative, to_primitive

GAMMA = 1.4


def _discretisation(**settings):
    fm = build_face_mesh(plate_cascade(n_up=4, n_blade=6, n_down=4, ny=5, cell="triangle", wave=0.1, jitter=0.3))
    return fm, Discretisation(fm, EulerSettings(**settings), BoundaryData(GAMMA, np.array([1.0, 0.0]), 0.7))


def _rough_state(fm, seed=3):
    """A positive, non-smooth primitive field: the limiter and the fallbacks have work to do."""
    rng = np.random.default_rng(seed)
    c = fm.centres
    return np.stack([0.9 + 0.2 * rng.random(len(c)), 0.5 + 0.2 * np.sin(4 * c[:, 0]) * rng.random(len(c)),
                     0.1 * np.cos(3 * c[:, 1]), 0.75 + 0.1 * rng.random(len(c))], axis=1)


@pytest.mark.parametrize("flux", ["roe", "hllc"])
@pytest.mark.parametrize("second_order", [False, True])
def test_residual_conserves(flux, second_order):
    """sum_i R_i = sum of the boundary fluxes: every interior flux leaves one cell and enters the other."""
    fm, disc = _discretisation(flux=flux)
    evaluation = disc.evaluate(to_conservative(_rough_state(fm), GAMMA), second_order)
    boundary = sum(b_flux.sum(axis=0) for _, _, b_flux in evaluation.boundary.values())
    scale = np.abs(evaluation.residual).sum()
    assert np.abs(evaluation.residual.sum(axis=0) - boundary).max() < 1e-13 * scale


def test_linear_field_is_reconstructed_exactly():
    """Unlimited, a field linear in x (periodic in y) has exact least-squares gradients, and the
    states reconstructed to the boundary faces are the field at their midpoints."""
    fm, disc = _discretisation(limiter="none")
    slope = np.array([0.1, 0.05, -0.02, -0.05])
    field = lambda x: np.array([1.0, 0.5, 0.1, 0.8]) + np.outer(x, slope)
    q = field(fm.centres[:, 0])
    grad = disc.gradients(q)
    assert np.abs(grad[:, 0] - slope).max() < 1e-12 and np.abs(grad[:, 1]).max() < 1e-12
    evaluation = disc.evaluate(to_conservative(q, GAMMA))
    assert np.all(evaluation.phi == 1.0)
    for tag, faces in fm.boundaries.items():
        assert np.abs(evaluation.boundary[tag][0] - field(faces.midpoint[:, 0])).max() < 1e-12, tag


@pytest.mark.parametrize("limiter", ["barth_jespersen", "venkatakrishnan"])
def test_limited_face_values_stay_within_the_neighbours(limiter):
    """q_i + phi_i grad q_i . r on every face of cell i lies within the extremes of q over the cell
    and its node neighbours (found here from the gradient stencil, not the limiter's node groups).
    Venkatakrishnan with eps -> 0 (K = 1e-6) keeps the bound too: phi d2 <= d1 for d1/d2 >= 0."""
    fm, disc = _discretisation(limiter=limiter, limiter_k=1e-6, limiter_length=None)
    q = _rough_state(fm)
    grad = disc.gradients(q)
    phi = disc.limiter_values(q, grad)
    assert np.all((phi >= 0.0) & (phi <= 1.0))
    high, low = q.copy(), q.copy()
    np.maximum.at(high, fm.stencil_cell, q[fm.stencil_other])
    np.minimum.at(low, fm.stencil_cell, q[fm.stencil_other])
    cells = np.concatenate([fm.face_owner, fm.face_neighbour, *(b.owner for b in fm.boundaries.values())])
    offsets = np.concatenate([disc.r_owner, disc.r_neighbour, *disc.r_boundary.values()])
    face_values = q[cells] + phi[cells] * np.einsum("fk,fkv->fv", offsets, grad[cells])
    assert np.all(face_values <= high[cells] + 1e-12) and np.all(face_values >= low[cells] - 1e-12)
    assert phi.min() < 0.5  # the rough field does limit


def test_frozen_limiter_gives_the_same_residual():
    fm, disc = _discretisation()
    U = to_conservative(_rough_state(fm), GAMMA)
    evaluation = disc.evaluate(U)
    assert np.array_equal(disc.evaluate(U, True, evaluation.phi).residual, evaluation.residual)


def test_a_zero_density_gives_a_non_finite_residual_not_an_exception():
    """numpy's floating-point semantics in the kernels (no ZeroDivisionError): the solver sees a
    non-finite residual and stops with its flagged result, as it did with the array code."""
    fm, disc = _discretisation()
    U = to_conservative(_rough_state(fm), GAMMA)
    U[5] = 0.0
    for second_order in (False, True):
        assert not np.all(np.isfinite(disc.evaluate(U, second_order).residual))
    first_order = disc.evaluate(U, False).residual
    touched = np.r_[5, fm.face_neighbour[fm.face_owner == 5], fm.face_owner[fm.face_neighbour == 5]]
    assert np.all(np.isfinite(np.delete(first_order, touched, axis=0)))  # only the cell's own faces


def test_array_functions_take_any_layout():
    rng = np.random.default_rng(0)
    q = np.column_stack([1 + rng.random(7), rng.random(7), rng.random(7), 1 + rng.random(7)])
    fortran, strided = np.asfortranarray(q), np.repeat(q, 2, axis=0)[::2]
    U = to_conservative(q, GAMMA)
    assert np.array_equal(to_conservative(fortran, GAMMA), U) and np.array_equal(to_conservative(strided, GAMMA), U)
    assert np.abs(to_primitive(np.asfortranarray(U), GAMMA) - q).max() < 1e-15
    normal = np.column_stack([np.cos(q[:, 1]), np.sin(q[:, 1])])
    flux = physical_flux(strided, np.asfortranarray(normal), GAMMA)
    assert np.abs(flux[:, 0] - q[:, 0] * (q[:, 1] * normal[:, 0] + q[:, 2] * normal[:, 1])).max() < 1e-15


def test_every_compiled_source_is_in_the_cache_digest():
    """compiled.py drops numba's cache when one of SOURCES changes: every file with a compiled
    function (or whose codes a kernel inlines: the registries) must be among them."""
    from solver.euler import compiled

    with_compiled = {str(path.relative_to(compiled.HERE)) for path in compiled.HERE.rglob("*.py")
                     if "@compiled" in path.read_text() or "import compiled" in path.read_text()}
    assert with_compiled <= set(compiled.SOURCES), with_compiled - set(compiled.SOURCES)
    assert {"limiters.py", "fluxes/__init__.py"} <= set(compiled.SOURCES)


def test_parallel_kernels_give_the_bits_of_one_thread():
    """The gradients, the limiter, the residual and the first-order Jacobian run on all of numba's
    threads, chunk by chunk and FACE_BLOCK faces at a time; each cell's sums keep the order of the
    serial loop, so any thread count and any face block give one thread's values to the bit (a
    floating-point sum depends on its order). 1,890 cells and 2,793 interior faces: several chunks
    of CHUNK and, with a block of 1,000 faces, three face blocks."""
    import numba

    from solver.euler import kernels
    from solver.euler.jacobian import JacobianAssembler

    fm = build_face_mesh(plate_cascade(n_up=12, n_blade=21, n_down=12, ny=21, cell="triangle", wave=0.1,
                                       jitter=0.3))
    disc = Discretisation(fm, EulerSettings(), BoundaryData(GAMMA, np.array([1.0, 0.0]), 0.7))
    assert fm.n_cells > 4 * kernels.CHUNK and len(fm.face_owner) > 2 * 1000
    rng = np.random.default_rng(1)
    q = np.stack([0.9 + 0.2 * rng.random(fm.n_cells), 0.5 + 0.2 * rng.random(fm.n_cells),
                  0.1 * rng.random(fm.n_cells), 0.75 + 0.1 * rng.random(fm.n_cells)], axis=1)
    U = to_conservative(q, GAMMA)
    assembler = JacobianAssembler(disc)

    def values(block):
        grad = disc.gradients(q)
        phi = disc.limiter_values(q, grad)
        residual = np.zeros((fm.n_cells, 4))
        kernels.interior_residual(disc.flux.code, True, q, grad, phi, fm.face_owner, fm.face_neighbour,
                                  disc.r_owner, disc.r_neighbour, fm.face_normal, fm.face_length, GAMMA, residual,
                                  block)
        data = np.zeros((len(assembler.indices), 4, 4))
        kernels.interior_jacobian(disc.flux.code, 0.75, U, fm.face_owner, fm.face_neighbour, fm.face_normal,
                                  fm.face_length, GAMMA, 1.5e-8, assembler.face_blocks, data, block)
        return grad, phi, residual, data, disc.evaluate(U).residual, assembler.matrix(U, np.ones(fm.n_cells)).data

    threads = numba.get_num_threads()
    numba.set_num_threads(1)
    try:
        serial = values(kernels.FACE_BLOCK)
    finally:
        numba.set_num_threads(threads)
    for block in (kernels.FACE_BLOCK, 1000):
        for one, many in zip(serial, values(block)):
            assert np.array_equal(one, many)
    assert np.abs(serial[2]).max() > 0 and np.abs(serial[3]).max() > 0


def test_the_compiled_spectral_sum_is_the_numpy_sums_to_the_bit():
    """implicit.spectral_sum (kernels.spectral_sum): sum over a cell's faces of (|u.n| + a) |f|, face
    states the mean of both sides, boundaries at the inside state, summed as numpy's bincounts were
    (owners, neighbours, then each boundary): the same bits as those array formulas."""
    from solver.euler.implicit import spectral_sum
    from solver.euler.state import sound_speed

    fm, disc = _discretisation()
    U = to_conservative(_rough_state(fm), GAMMA)
    q = to_primitive(U, GAMMA)
    face = 0.5 * (q[fm.face_owner] + q[fm.face_neighbour])
    lam = (np.abs(np.einsum("fk,fk->f", face[:, 1:3], fm.face_normal)) + sound_speed(face, GAMMA)) * fm.face_length
    expected = np.bincount(fm.face_owner, lam, fm.n_cells) + np.bincount(fm.face_neighbour, lam, fm.n_cells)
    for faces in fm.boundaries.values():
        qb = q[faces.owner]
        lam_b = (np.abs(np.einsum("fk,fk->f", qb[:, 1:3], faces.normal)) + sound_speed(qb, GAMMA)) * faces.length
        expected += np.bincount(faces.owner, lam_b, fm.n_cells)
    assert np.array_equal(spectral_sum(disc, U), expected)
