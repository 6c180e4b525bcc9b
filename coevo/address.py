"""Kernels that call a big kernel through its machine address, not by name.

When a Numba kernel calls another by name, Numba links the callee's code into the caller's
and optimises the whole again: every caller pays the callee's optimisation once more, at
every level of nesting (the trial was compiled into three kernels, the bytecode compiler
into four; docs/workflow.md, "The first minute"). A :class:`Callee` is compiled once, for
one declared signature, and its callers reach it through an address they take as an
argument (an address is never a constant in cached code: it differs in every process).
The call is Numba's own calling convention, so arrays, tuples and generators pass as in a
call by name, an error status propagates, and results are bit for bit the same.
"""

from __future__ import annotations

import numba as nb
from numba.core import cgutils, types
from numba.extending import intrinsic


class Callee:
    """``dispatcher`` compiled for ``args`` (returning ``returns``), called from other
    kernels as ``callee.call(address, (arg, ...))`` with ``address`` from
    :meth:`address`, passed in by the Python caller."""

    def __init__(self, dispatcher, args: tuple, returns) -> None:
        self.dispatcher = dispatcher
        self.args = tuple(args)
        self.returns = returns
        self._address: list[int] = []
        self.call = _call_intrinsic(dispatcher.py_func.__name__, self.args, returns)

    def address(self) -> int:
        """The machine address of the compiled kernel (compiled, or loaded from the disk
        cache, on the first call in a process)."""
        if not self._address:
            self.dispatcher.compile(self.args)
            cres = self.dispatcher.overloads[self.args]
            if cres.signature.return_type != self.returns:
                raise RuntimeError(
                    f"{self.dispatcher.py_func.__name__} returns "
                    f"{cres.signature.return_type}, not the declared {self.returns}")
            self._address.append(
                cres.library.get_pointer_to_function(cres.fndesc.llvm_func_name))
        return self._address[0]


def _call_intrinsic(name: str, declared: tuple, returns):
    @intrinsic
    def call(typingctx, address, args):
        """``name(*args)`` through ``address``; ``args`` must have the declared types
        (literals allowed), checked when the caller compiles."""
        if not isinstance(address, types.Integer) or not isinstance(args, types.BaseTuple):
            return None
        if len(args) != len(declared):
            raise nb.core.errors.TypingError(
                f"{name} by address: {len(args)} arguments, it takes {len(declared)}")
        for k, (have, want) in enumerate(zip(args, declared, strict=True)):
            if types.unliteral(have) != want:
                raise nb.core.errors.TypingError(
                    f"{name} by address: argument {k} is {have}, the declared is {want}")
        sig = returns(address, args)

        def codegen(context, builder, sig, llargs):
            at, tup = llargs
            vals = [context.cast(builder, builder.extract_value(tup, k), have, want)
                    for k, (have, want) in enumerate(zip(sig.args[1], declared, strict=True))]
            fnty = context.call_conv.get_function_type(returns, declared)
            fn = builder.inttoptr(context.cast(builder, at, sig.args[0], types.int64),
                                  fnty.as_pointer())
            status, out = context.call_conv.call_function(builder, fn, returns, declared,
                                                          vals)
            with cgutils.if_unlikely(builder, status.is_error):
                context.call_conv.return_status_propagate(builder, status)
            return out

        return sig, codegen

    return call
