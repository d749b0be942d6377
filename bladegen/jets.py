"""Truncated Taylor series ("jets") for exact derivatives of composed smooth functions.

A jet of order K holds the Taylor coefficients c_0..c_K of a function f(w0 + h) in h, so that
f^(k)(w0) = k! c_k. Arithmetic on jets composes functions exactly to order K; it gives the
leading-edge curve and the spline-to-parabola distance their first to fourth derivatives
without finite differences. Coefficients live on the last axis, so jets broadcast like numpy
arrays over any leading shape.
"""

from __future__ import annotations

from functools import cache
from math import factorial

import numpy as np
from numpy._core.multiarray import correlate  # np.convolve's own kernel, without its argument checks


class Jet:
    """Taylor coefficients c[..., k] of a function of h about h = 0, truncated at order K."""

    __array_priority__ = 100  # numpy scalars and arrays defer to Jet's operators

    def __init__(self, coefficients):
        self.c = np.asarray(coefficients, dtype=float)

    @classmethod
    def _of(cls, c: np.ndarray) -> Jet:
        """The jet of the float array c (taken as it is, not copied): the arithmetic's results."""
        jet = object.__new__(cls)
        jet.c = c
        return jet

    @property
    def order(self) -> int:
        return self.c.shape[-1] - 1

    @classmethod
    def variable(cls, value, order: int) -> Jet:
        """The independent variable w = value + h."""
        value = np.asarray(value, dtype=float)
        c = np.zeros(value.shape + (order + 1,))
        c[..., 0] = value
        if order >= 1:
            c[..., 1] = 1.0
        return cls(c)

    @classmethod
    def constant(cls, value, order: int) -> Jet:
        value = np.asarray(value, dtype=float)
        c = np.zeros(value.shape + (order + 1,))
        c[..., 0] = value
        return cls(c)

    def derivatives(self) -> np.ndarray:
        """f, f', f'', ... f^(K) at h = 0, on the last axis."""
        return self.c * np.array([factorial(k) for k in range(self.order + 1)], dtype=float)

    @property
    def value(self) -> np.ndarray:
        return self.c[..., 0]

    def _lift(self, other) -> Jet:
        if isinstance(other, Jet):
            return other
        return Jet.constant(other, self.order)

    def _plus_constant(self, c: np.ndarray, value) -> Jet:
        """The jet of coefficients c (self's or their negatives) plus the constant `value`: only
        c_0 moves (value broadcasts against c_0)."""
        if type(value) is not float:
            value = np.asarray(value, dtype=float)
        if type(value) is float or value.ndim == 0 or value.shape == c.shape[:-1]:
            shifted = c.copy()
        else:
            shifted = np.array(np.broadcast_to(c, np.broadcast_shapes(c.shape, value.shape + (1,))))
        shifted[..., 0] += value
        return Jet._of(shifted)

    def __add__(self, other):
        if not isinstance(other, Jet):
            return self._plus_constant(self.c, other)
        return Jet._of(self.c + other.c)

    __radd__ = __add__

    def __neg__(self):
        return Jet._of(-self.c)

    def __sub__(self, other):
        if not isinstance(other, Jet):
            return self._plus_constant(self.c, -other if type(other) is float else -np.asarray(other, dtype=float))
        return Jet._of(self.c - other.c)

    def __rsub__(self, other):
        return self._plus_constant(-self.c, other)

    def __mul__(self, other):
        if type(other) is float:  # a float times each coefficient, as the array below has it
            return Jet._of(self.c * other)
        if not isinstance(other, Jet):
            return Jet._of(self.c * np.asarray(other, dtype=float)[..., None])
        if self.c.ndim == 1 and other.c.ndim == 1:  # np.convolve(a, b), its longer operand first
            a, b = (self.c, other.c) if self.c.size >= other.c.size else (other.c, self.c)
            return Jet._of(correlate(a, b[::-1], "full")[: self.order + 1])
        order = self.order
        terms = self.c[..., :, None] * other.c[..., None, :]  # a_i b_j, all in one product
        product = terms[..., 0, :].copy()  # c_k = sum_{i <= k} a_i b_{k-i}, the truncated Cauchy product, summed in i
        for i in range(1, order + 1):
            product[..., i:] += terms[..., i, :order + 1 - i]
        return Jet._of(product)

    __rmul__ = __mul__

    def __truediv__(self, other):
        if not isinstance(other, Jet):
            return Jet._of(self.c / np.asarray(other, dtype=float)[..., None])
        return self * other.power(-1.0)

    def __rtruediv__(self, other):
        return self._lift(other) * self.power(-1.0)

    def power(self, p: float) -> Jet:
        """a^p by the recurrence b_k = 1/(k a_0) sum_{j=1..k} (p j - k + j) a_j b_{k-j}."""
        a = self.c
        a0 = a[..., 0]
        if a.ndim == 1 and a.size <= PAIRWISE_BLOCK and a0 != 0.0:  # one jet: the same float operations one by one
            return Jet._of(np.array(_power_floats(a.tolist(), float(a0**p), float(p))))
        b = np.zeros(a.shape)
        b[..., 0] = a0**p
        for k, weights in enumerate(_power_weights(float(p), self.order), start=1):
            b[..., k] = np.add.reduce(weights * a[..., 1 : k + 1] * b[..., k - 1 :: -1], axis=-1) / (k * a0)
        return Jet._of(b)

    def sqrt(self) -> Jet:
        return self.power(0.5)


PAIRWISE_BLOCK = 8
"""numpy adds fewer than this many terms one by one from 0 (np.add.reduce; longer sums pairwise), so a
shorter sum of Python floats added in order from 0.0 is its sum bit for bit."""


def _power_floats(a: list[float], b0: float, p: float) -> list[float]:
    """`Jet.power`'s recurrence for one jet in Python floats (a_0 != 0; b0 = a_0^p as numpy computes it):
    each term (w_j a_j) b_(k-j) and each sum from 0.0 in j order, as the array form takes them."""
    b = [b0]
    for k, weights in enumerate(_power_weight_lists(p, len(a) - 1), start=1):
        total = 0.0
        for j in range(1, k + 1):
            total += weights[j - 1] * a[j] * b[k - j]
        b.append(total / (k * a[0]))
    return b


@cache
def _power_weight_lists(p: float, order: int) -> tuple[list[float], ...]:
    """`_power_weights` as lists of Python floats."""
    return tuple(w.tolist() for w in _power_weights(p, order))


@cache
def _power_weights(p: float, order: int) -> tuple[np.ndarray, ...]:
    """The weights p j - k + j, j = 1..k, of `Jet.power`'s recurrence for k = 1..order (read-only)."""
    weights = []
    for k in range(1, order + 1):
        j = np.arange(1, k + 1)
        w = p * j - k + j
        w.flags.writeable = False
        weights.append(w)
    return tuple(weights)


def polyval(coefficients, x: Jet) -> Jet:
    """sum_k coefficients[..., k] x^k by Horner's rule; coefficients broadcast against x."""
    coefficients = np.asarray(coefficients, dtype=float)
    result = Jet.constant(coefficients[..., -1], x.order)
    for k in range(coefficients.shape[-1] - 2, -1, -1):
        result = result * x
        result.c[..., 0] += coefficients[..., k]  # in place: the product is new and at least the coefficients' shape
    return result
