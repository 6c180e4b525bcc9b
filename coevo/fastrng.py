"""A numpy ``Generator`` handed to compiled code by its bit generator's pointers.

Numba unboxes a ``Generator`` argument on every call by reading its bit generator's
``ctypes`` interface (three ``ctypes.cast``, a Python ``typeof``): some 18 us, more than
many of the kernels that take one (a tournament, an offspring layout). :func:`pointers`
reads that interface once per generator; a kernel takes the tuple and rebuilds Numba's
``Generator`` from it with :func:`generator`, as Numba's unboxing would. The draws are
Numba's own methods on the same bit generator state, so they are those of the kernel
given the ``Generator`` itself (tested: ``tests/layouts/test_vary_fast.py``,
``tests/pools/test_fastrng.py``). The field names are Numba's; a Numba that renamed them
fails at compile time, not silently.
"""

from __future__ import annotations

import ctypes

import numba as nb
import numpy as np
from numba.core import cgutils, types
from numba.extending import intrinsic


def pointers(rng: np.random.Generator) -> tuple[int, int, int, int, int]:
    """What Numba reads from ``rng`` to unbox it (its bit generator's ``ctypes`` interface:
    state address, state, ``next_uint64``, ``next_uint32``, ``next_double``), read once per
    generator: Numba reads it on every call (three ``ctypes.cast``, a Python ``typeof``:
    some 17 us here, five times this module's whole offspring). The caller keeps ``rng``
    alive while a kernel runs on these."""
    bg = rng.bit_generator
    hit = _POINTERS.get(id(bg))
    if hit is not None and hit[0] is bg:
        return hit[1]
    c = bg.ctypes

    def address(fn) -> int:
        return int(ctypes.cast(fn, ctypes.c_void_p).value)

    out = (int(c.state_address), int(c.state.value), address(c.next_uint64),
           address(c.next_uint32), address(c.next_double))
    if len(_POINTERS) >= 64:  # generators come and go in tests: stay small
        _POINTERS.clear()
    _POINTERS[id(bg)] = (bg, out)  # the entry holds bg: its id is not reused meanwhile
    return out


_POINTERS: dict[int, tuple[object, tuple[int, int, int, int, int]]] = {}


@intrinsic
def generator(typingctx, ptrs):
    """A Numba ``Generator`` on :func:`pointers`, built as Numba's unboxing builds one
    (``numba.core.boxing.unbox_numpy_random_generator``) but with no Python object behind
    it (a null parent and meminfo: nothing to box back or release)."""
    if not (isinstance(ptrs, types.UniTuple) and ptrs.count == 5
            and isinstance(ptrs.dtype, types.Integer)):
        return None
    gen_type = types.NumPyRandomGeneratorType("numpy_random_generator")
    bit_type = types.NumPyRandomBitGeneratorType("bit_generator")

    def codegen(context, builder, signature, args):
        vals = cgutils.unpack_tuple(builder, args[0])
        uintp = context.get_value_type(types.uintp)
        bg = cgutils.create_struct_proxy(bit_type)(context, builder)
        bg.parent = cgutils.get_null_value(context.get_value_type(types.pyobject))
        bg.state_address = builder.bitcast(vals[0], uintp)
        bg.state = builder.bitcast(vals[1], uintp)
        bg.fnptr_next_uint64 = builder.bitcast(vals[2], uintp)
        bg.fnptr_next_uint32 = builder.bitcast(vals[3], uintp)
        bg.fnptr_next_double = builder.bitcast(vals[4], uintp)
        bg.bit_generator = cgutils.get_null_value(uintp)
        gen = cgutils.create_struct_proxy(gen_type)(context, builder)
        gen.bit_generator = bg._getvalue()
        gen.meminfo = cgutils.get_null_value(
            context.get_value_type(types.MemInfoPointer(types.voidptr)))
        gen.parent = cgutils.get_null_value(context.get_value_type(types.pyobject))
        return gen._getvalue()

    return gen_type(ptrs), codegen


@nb.njit(cache=True, nogil=True)
def below(rng, n):
    """``rng.integers(0, n)``, the same draw. Every kernel's bounded integer goes through
    this one function so that Numba builds its ``integers`` once: it built it anew for each
    argument type and calling kernel, about half a second of compiling each, ten times in a
    host-parasite run. Callers pass ``n`` as an int64 (one signature)."""
    return rng.integers(0, n)
