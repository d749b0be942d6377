"""Restricted additive Schwarz (RAS) preconditioner of the implicit matrix V/dt + J1.

The cells are split by METIS (``pymetis.part_graph`` of the cell graph, ``ordering.cell_graph``)
into P = ceil(cells / subdomain_cells) parts Omega_i, each grown by ``overlap`` layers of face
neighbours to Omega_i'. Every factorisation takes the diagonal block A_i = R_i A R_i^T of each
grown subdomain (R_i: restriction to Omega_i''s unknowns) and factorises it with the sparse LU of
``factors.py`` (MKL PARDISO where it loads, SuperLU otherwise) in the factors' precision; a solve is

    M^-1 r = sum_i R~_i^T A_i^-1 R_i r,

R~_i^T putting back only the unknowns of Omega_i itself (the restricted form of Cai & Sarkis,
SIAM J. Sci. Comput. 21, 1999: no overlap summed twice, one fixed non-symmetric linear operator,
so ``fixed = True`` as for LU factors). Cost and memory per subdomain depend on its size only, so
both grow linearly with the cells at a fixed ``subdomain_cells``; one subdomain is the full LU.
What that buys on a 2D mesh is small: the LU's fill is ~n log n, so parts save only the log
(A2 finer, parts of 1,000-16,000 cells: 60-85 % of the whole LU's fill), while the GMRES iterations
grow with the parts. Measured on A2 (``benchmarks/bench_schwarz.py``, docs/euler.md "Restricted
additive Schwarz"): slower than PARDISO from the fine level up, finest's peak 10 % lower; not the default.

The partition, the grown subdomains and each A_i's positions in the matrix's blocks are made once,
from the first matrix (the pattern is fixed); every ``factorise`` gathers the blocks and
refactorises each subdomain's LU on its analysed pattern.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from . import pardiso
from .errors import EulerInputError
from .ilu import block_matrix
from .ordering import cell_graph

BLOCK = 4
SUBDOMAIN_CELLS = 8000
OVERLAP = 2


@dataclass(frozen=True)
class SchwarzSettings:
    """Sizes of the subdomains, validated at construction."""

    subdomain_cells: int
    """Target cells of a subdomain before its overlap [-]; the parts are ceil(cells / this)."""
    overlap: int
    """Layers of face neighbours added to every part [-]; 0: block Jacobi on the parts."""
    coarse: bool = False
    """Add the coarse correction (one 4-unknown block a part, Galerkin; see ``CoarseSpace``)."""

    def __post_init__(self):
        if not (isinstance(self.subdomain_cells, int) and self.subdomain_cells >= 1):
            raise EulerInputError(f"schwarz subdomain_cells = {self.subdomain_cells!r} is not allowed; "
                                  "use an integer >= 1 (e.g. 2000-10000)")
        if not (isinstance(self.overlap, int) and self.overlap >= 0):
            raise EulerInputError(f"schwarz overlap = {self.overlap!r} is not allowed; use an integer >= 0 (e.g. 1 or 2)")
        if not isinstance(self.coarse, bool):
            raise EulerInputError(f"schwarz coarse = {self.coarse!r} is not allowed; use True or False")


def partition(graph: sp.csr_matrix, parts: int) -> np.ndarray:
    """The part (0 .. parts - 1) of every vertex of the symmetric ``graph``, METIS k-way."""
    if parts == 1:
        return np.zeros(graph.shape[0], np.int64)
    import pymetis

    _, membership = pymetis.part_graph(parts, pymetis.CSRAdjacency(graph.indptr, graph.indices))
    return np.asarray(membership, np.int64)


def grow(graph: sp.csr_matrix, inside: np.ndarray, layers: int) -> np.ndarray:
    """Boolean mask of ``inside`` (mask) and its neighbours ``layers`` deep in ``graph``."""
    grown = inside.copy()
    for _ in range(layers):
        grown |= (graph @ grown.astype(np.int8)) > 0
    return grown


@dataclass(frozen=True)
class Subdomain:
    """One grown subdomain: its cells (sorted), the local block pattern of A_i with each block's
    position in the matrix's blocks, and the local and global unknowns it owns (R~_i)."""

    unknowns: np.ndarray  # global unknowns of the grown cells, cell by cell
    indptr: np.ndarray
    indices: np.ndarray
    positions: np.ndarray  # block k of A_i is block positions[k] of the matrix
    owned_local: np.ndarray  # local unknowns of the part's own cells
    owned_global: np.ndarray  # their global unknowns


def subdomain(blocks: sp.csr_matrix, cells: np.ndarray, owned: np.ndarray) -> Subdomain:
    """The Subdomain of the sorted grown ``cells`` of the block-position matrix ``blocks`` (data:
    block index + 1), owning the boolean ``owned`` (per grown cell)."""
    local = blocks[cells][:, cells].tocsr()
    local.sort_indices()
    lanes = np.arange(BLOCK)
    own = np.flatnonzero(owned)
    return Subdomain(unknowns=(BLOCK * cells[:, None] + lanes).ravel(),
                     indptr=local.indptr.astype(np.int32), indices=local.indices.astype(np.int32),
                     positions=(local.data - 1).astype(np.int64),
                     owned_local=(BLOCK * own[:, None] + lanes).ravel(),
                     owned_global=(BLOCK * cells[own][:, None] + lanes).ravel())


def decompose(matrix: sp.bsr_matrix, settings: SchwarzSettings) -> tuple[np.ndarray, list[Subdomain]]:
    """The part of every cell and the grown subdomains of the 4x4-block ``matrix``'s cell graph."""
    n = matrix.shape[0] // BLOCK
    graph = cell_graph(matrix)
    membership = partition(graph, math.ceil(n / settings.subdomain_cells))
    blocks = sp.csr_matrix((np.arange(1, len(matrix.indices) + 1), matrix.indices, matrix.indptr), shape=(n, n))
    result = []
    for part in range(int(membership.max()) + 1):
        inside = membership == part
        cells = np.flatnonzero(grow(graph, inside, settings.overlap))
        result.append(subdomain(blocks, cells, inside[cells]))
    return membership, result


class CoarseSpace:
    """The coarse correction C = R_0^T A_0^-1 R_0 with A_0 = R_0 A R_0^T (Galerkin), R_0 the sums
    of each unknown over the cells of a part (4 unknowns a part: the piecewise-constant states,
    which the interior fluxes of a conservative scheme nearly annihilate). On the tests' cascade it
    halves the GMRES iterations of 41 parts; on A2's Newton steps it took off only 1-3 of 20-30, so
    it is off by default. A_0's 4x4 block (p, q) is the sum of A's blocks (i, j) with i in part p and j in part
    q, summed block by block (no scalar copy of A); A_0 is dense (4 P unknowns), LU-factorised in
    double precision."""

    def __init__(self, membership: np.ndarray, matrix: sp.bsr_matrix):
        self.membership = membership
        self.parts = int(membership.max()) + 1
        rows = np.repeat(np.arange(len(matrix.indptr) - 1), np.diff(matrix.indptr))
        self.block_parts = (membership[rows] * self.parts + membership[matrix.indices]).astype(np.int64)
        self.lu = None

    def factorise(self, matrix: sp.bsr_matrix):
        import scipy.linalg as sla

        P = self.parts
        data = matrix.data.reshape(-1, BLOCK * BLOCK)
        coarse = np.stack([np.bincount(self.block_parts, data[:, k], P * P) for k in range(BLOCK * BLOCK)], axis=1)
        self.lu = sla.lu_factor(coarse.reshape(P, P, BLOCK, BLOCK).transpose(0, 2, 1, 3).reshape(BLOCK * P, BLOCK * P))

    def solve(self, r: np.ndarray) -> np.ndarray:
        """C r."""
        import scipy.linalg as sla

        r = r.reshape(-1, BLOCK)
        sums = np.stack([np.bincount(self.membership, r[:, k], self.parts) for k in range(BLOCK)], axis=1)
        return sla.lu_solve(self.lu, sums.ravel()).reshape(-1, BLOCK)[self.membership].ravel()


def _lu(precision: str):
    """A sparse LU of one subdomain: PARDISO where MKL loads, else SuperLU (``factors.py``)."""
    from .factors import PRECISIONS, SuperLUFactors

    if pardiso.available():
        return pardiso.PardisoLU(PRECISIONS[precision])
    return SuperLUFactors(precision)


class SchwarzFactors:
    """``factorise(matrix)`` (4x4-block matrix on a fixed pattern), then ``solve(b)`` = M^-1 b of
    restricted additive Schwarz (float64 in and out); ``settings`` None: the module's
    SUBDOMAIN_CELLS and OVERLAP."""

    fixed = True  # one fixed linear operator: GMRES need not keep its directions

    def __init__(self, precision: str = "single", settings: SchwarzSettings | None = None):
        from .factors import _dtype

        self.dtype = _dtype(precision)
        self.precision = precision
        self.matrix_dtype = self.dtype  # assembled in the factors' precision, as the LU factors' matrix
        self.settings = SchwarzSettings(SUBDOMAIN_CELLS, OVERLAP) if settings is None else settings
        self.subdomains = None  # from the first matrix
        self.factors = []
        self.coarse = None  # CoarseSpace, with settings.coarse
        self.matrix = None  # the factorised matrix, kept for the coarse correction's product

    def factorise(self, matrix):
        matrix = block_matrix(matrix)
        if self.subdomains is None:
            membership, self.subdomains = decompose(matrix, self.settings)
            self.factors = [_lu(self.precision) for _ in self.subdomains]
            if self.settings.coarse and len(self.subdomains) > 1:
                self.coarse = CoarseSpace(membership, matrix)
        if self.coarse is not None:
            self.coarse.factorise(matrix)
            self.matrix = matrix
        data = matrix.data
        for part, lu in zip(self.subdomains, self.factors):
            size = len(part.indptr) - 1
            local = sp.bsr_matrix((data[part.positions], part.indices, part.indptr),
                                  shape=(BLOCK * size, BLOCK * size))
            lu.factorise(local)

    def _restricted(self, b: np.ndarray) -> np.ndarray:
        x = np.empty(len(b))
        for part, lu in zip(self.subdomains, self.factors):
            x[part.owned_global] = lu.solve(b[part.unknowns])[part.owned_local]
        return x

    def solve(self, b: np.ndarray) -> np.ndarray:
        """M^-1 b; with the coarse correction z = C b + M_RAS^-1 (b - A C b) (coarse, then the
        subdomains on the residual it leaves: M^-1 = C + M_RAS^-1 (I - A C), one fixed operator)."""
        if self.coarse is None:
            return self._restricted(b)
        z = self.coarse.solve(b)
        return z + self._restricted(b - self.matrix @ z)
