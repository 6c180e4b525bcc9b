"""GP programs as flat prefix arrays, their Lisp text, and their bytecode.

A program is three parallel arrays in prefix order: ``op`` (opcode), ``arity`` (number of
children) and ``value`` (the literal, for constants). ``size[i]`` is the length of the subtree
rooted at ``i``, so a subtree is the slice ``[i, i + size[i])``: crossover and mutation are
array splices. Everything here is iterative, so deep programs do not hit Python's recursion
limit.
"""

from __future__ import annotations

import math
import re
from functools import cached_property

import numpy as np

from coevo.arrays import readonly
from coevo.lang import kernels
from coevo.lang import opcodes as oc


def _frozen(arrays) -> tuple[np.ndarray, ...]:
    """The arrays as a tuple, each read-only (programs are immutable and share them)."""
    arrays = tuple(arrays)
    for a in arrays:
        a.setflags(write=False)
    return arrays

class ProgramError(ValueError):
    """A program text or program array that is not a valid critter program."""


class ProgramSyntaxError(ProgramError):
    """A program text that does not parse; names the token and where it stands."""

    def __init__(self, message: str, token: str | None = None, position: int | None = None,
                 text: str | None = None):
        self.token = token
        self.position = position
        where = ""
        if position is not None and text is not None:
            line = text.count("\n", 0, position) + 1
            col = position - (text.rfind("\n", 0, position) + 1) + 1
            where = f" at position {position} (line {line}, column {col})"
        elif position is not None:
            where = f" at position {position}"
        tok = f" {token!r}" if token is not None else ""
        super().__init__(f"{message}{tok}{where}" if tok or where else message)


_LITERAL = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?\Z")
#: a comment (``;`` to the end of the line), a parenthesis, or an atom
_TOKEN = re.compile(r";[^\n]*|\(|\)|[^\s();]+")


def format_number(v: float) -> str:
    """Shortest text that parses back to exactly ``v`` (integers without a point)."""
    if v == 0.0:
        return "-0.0" if math.copysign(1.0, v) < 0 else "0"
    if v.is_integer() and abs(v) < 1e16:
        return str(int(v))
    return repr(float(v))


class Program:
    """An immutable critter program: prefix arrays plus cached text and bytecode.

    Two programs are equal when their canonical Lisp text is equal (the pool's uniqueness rule).
    """

    __slots__ = ("op", "arity", "value", "__dict__")

    def __init__(self, op, arity, value):
        op = np.ascontiguousarray(op, dtype=np.int8)
        arity = np.ascontiguousarray(arity, dtype=np.int32)
        value = np.ascontiguousarray(value, dtype=np.float64)
        if not (op.ndim == arity.ndim == value.ndim == 1 and op.size == arity.size == value.size):
            raise ProgramError("op, arity and value must be 1-d arrays of one length")
        if op.size == 0:
            raise ProgramError("a program has at least one node")
        for a in (op, arity, value):
            a.setflags(write=False)
        self.op, self.arity, self.value = op, arity, value
        self._validate()

    @classmethod
    def trusted(cls, op: np.ndarray, arity: np.ndarray, value: np.ndarray,
                size: np.ndarray | None = None) -> Program:
        """A program of arrays already known to be well formed and of the right dtypes
        (``int8``, ``int32``, ``float64``, contiguous: what the compiled variation returns),
        without the checks of ``__init__``; the arrays are taken, not copied."""
        self = cls.__new__(cls)
        for a in (op, arity, value):
            a.setflags(write=False)
        self.op, self.arity, self.value = op, arity, value
        if size is not None:
            size.setflags(write=False)
            self.__dict__["size"] = size
        return self

    @classmethod
    def many(cls, op: np.ndarray, arity: np.ndarray, value: np.ndarray, off: np.ndarray,
             texts: list[str] | None = None) -> list[Program]:
        """:meth:`trusted` programs ``p`` of nodes ``off[p]:off[p + 1]`` of three read-only
        arrays stored back to back (views, not copies), with their :attr:`text` when
        ``texts`` gives it; one loop, for the thousands of children a compiled call makes."""
        for a in (op, arity, value):
            if a.flags.writeable:
                raise ValueError("Program.many takes read-only arrays (its programs share them)")
        b = off.tolist()
        new = cls.__new__
        out = []
        for k in range(len(b) - 1):
            x, y = b[k], b[k + 1]
            p = new(cls)
            p.op, p.arity, p.value = op[x:y], arity[x:y], value[x:y]
            if texts is not None:
                p.__dict__["text"] = texts[k]
            out.append(p)
        return out

    # -- construction -----------------------------------------------------------------
    def _validate(self) -> None:
        problem, i, need = kernels.check_program(self.op, self.arity, self.value,
                                                 kernels.FIXED, kernels.MINIMUM)
        if problem == kernels.OK:
            return
        if problem == kernels.AFTER_END:
            raise ProgramError(f"nodes after the end of the program, from index {i}")
        if problem == kernels.INCOMPLETE:
            raise ProgramError(f"program is incomplete: {need} argument(s) missing")
        o, n = int(self.op[i]), int(self.arity[i])
        if problem == kernels.CONST_ARITY:
            raise ProgramError(f"constant at index {i} has arity {n}")
        if problem == kernels.NOT_FINITE:
            raise ProgramError(f"constant at index {i} is not finite: {self.value[i]}")
        if problem == kernels.BAD_ARITY:
            raise ProgramError(f"{oc.check_arity(o, n)} (node {i})")
        raise ProgramError(f"unknown opcode {o} at index {i}")

    @cached_property
    def size(self) -> np.ndarray:
        """Subtree sizes in prefix order."""
        size = kernels.subtree_sizes(self.arity)
        size.setflags(write=False)
        return size

    @cached_property
    def depth(self) -> int:
        """Depth of the tree (a lone constant has depth 1)."""
        best, stack = 0, []  # stack of remaining-children counters with their depth
        for i in range(self.op.size):
            d = len(stack) + 1
            best = max(best, d)
            n = int(self.arity[i])
            if n:
                stack.append(n)
            else:
                while stack:
                    stack[-1] -= 1
                    if stack[-1]:
                        break
                    stack.pop()
        return best

    def __len__(self) -> int:
        return int(self.op.size)

    # -- text ------------------------------------------------------------------------
    @cached_property
    def text(self) -> str:
        """The Lisp form, e.g. ``(turn (look-for-obstacle 0.1))``: one token per node, the
        closing parentheses glued to the token that completes them, joined by spaces.
        Printed by a compiled printer (every offspring is printed: its text is its key)."""
        return print_text(self.op, self.arity, self.value)

    def __str__(self) -> str:
        return self.text

    def __repr__(self) -> str:
        return f"Program({self.text!r})"

    def __eq__(self, other) -> bool:
        return isinstance(other, Program) and self.text == other.text

    def __hash__(self) -> int:
        return hash(self.text)

    # -- bytecode --------------------------------------------------------------------
    @cached_property
    def code(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Postfix bytecode ``(op, iarg, farg)`` with jumps: what the Numba interpreter runs.

        ``iflte a b c d`` compiles to ``a b JNLE(->d) c JMP(->end) d``, so only the branch
        taken is evaluated; arguments are emitted left to right, so side effects of ``turn``
        happen in reading order.
        """
        if "size" in self.__dict__:
            return _frozen(kernels.compile_code(self.op, self.arity, self.value, self.size))
        # the sizes and the bytecode in one compiled call
        return self._keep_size(kernels.bytecode(self.op, self.arity, self.value))

    def _keep_size(self, size_and_code) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Keep the subtree sizes a kernel computed with the code (if not yet known)."""
        size, *code = size_and_code
        if "size" not in self.__dict__:
            size.setflags(write=False)
            self.__dict__["size"] = size
        return _frozen(code)

    @cached_property
    def run_code(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The bytecode the engine runs: the program with every subtree that neither looks
        nor turns folded into the constant the interpreter computes for it and every
        ``iflte`` whose comparison is such a subtree replaced by the branch it always takes
        (``kernels.fold_pure``), compiled with superinstructions (``kernels.run_bytecode``:
        constants as immediate operands, two-argument arithmetic, fused look-and-branch):
        the same trials as :attr:`code`, bit for bit, in fewer instructions (``brute=True``
        runs :attr:`code`)."""
        # writable copies: the births loop compiles the kernel for its own (writable) arrays,
        # and a second signature for read-only ones would compile it twice
        return self._keep_size(kernels.run_bytecode(
            *(np.array(a) for a in (self.op, self.arity, self.value))))

    @cached_property
    def packed(self) -> np.ndarray:
        """The bytecode as one int64 array ``[op | iarg << 8, bits of farg, ...]``, so that a
        batch of programs packs with a single concatenation."""
        cop, cia, cfa = self.code
        out = np.empty(2 * len(cop), dtype=np.int64)
        out[0::2] = cop.astype(np.int64) | (cia.astype(np.int64) << 8)
        out[1::2] = cfa.view(np.int64)
        out.setflags(write=False)
        return out

    # -- editing ---------------------------------------------------------------------
    def subtree(self, i: int) -> Program:
        j = i + int(self.size[i])
        return Program(self.op[i:j], self.arity[i:j], self.value[i:j])

    def replace(self, i: int, donor: Program) -> Program:
        """This program with the subtree at ``i`` replaced by ``donor`` (an array splice)."""
        j = i + int(self.size[i])
        return Program(np.concatenate([self.op[:i], donor.op, self.op[j:]]),
                       np.concatenate([self.arity[:i], donor.arity, self.arity[j:]]),
                       np.concatenate([self.value[:i], donor.value, self.value[j:]]))


def print_python(op: np.ndarray, arity: np.ndarray, value: np.ndarray) -> str:
    """The Lisp text by the plain Python printer: the definition :func:`print_text` (the
    compiled one) is tested against."""
    ops, ar = op.tolist(), arity.tolist()
    tokens: list[str] = []
    pending: list[int] = []  # arguments still missing, per open list
    for i, o in enumerate(ops):
        n = ar[i]
        if o == oc.CONST:
            tok = format_number(float(value[i]))
        else:
            tok = "(" + oc.NAMES[o] + (")" if n == 0 else "")
        if n:
            pending.append(n)
        else:
            while pending:
                pending[-1] -= 1
                if pending[-1]:
                    break
                pending.pop()
                tok += ")"
        tokens.append(tok)
    return " ".join(tokens)


class Printer:
    """The compiled printer's tables: function names by opcode, and the text of every
    literal met so far by its bits (appended to as new constants appear). Not for two
    threads at once: a thread that prints beside the run's (a background writer) keeps its
    own."""

    def __init__(self) -> None:
        names = [oc.NAMES.get(o, "").encode() for o in range(max(oc.NAMES) + 1)]
        self.name_off = np.zeros(len(names) + 1, dtype=np.int64)
        np.cumsum([len(b) for b in names], out=self.name_off[1:])
        self.name_buf = np.frombuffer(b"".join(names), dtype=np.uint8).copy()
        self.keys = np.zeros(0, dtype=np.int64)  # the literals' bits, sorted
        self.slots = np.zeros(0, dtype=np.int64)  # each one's text slot
        self.const_buf = np.zeros(1024, dtype=np.uint8)
        self.const_off = np.zeros(65, dtype=np.int64)
        self.count = 0

    def add(self, bits: int, v: float) -> None:
        tok = format_number(v).encode()
        end = int(self.const_off[self.count]) + len(tok)
        if end > self.const_buf.size:
            self.const_buf = np.concatenate([self.const_buf, np.zeros(max(end, self.const_buf
                                                                          .size), np.uint8)])
        if self.count + 2 > self.const_off.size:
            self.const_off = np.concatenate([self.const_off, np.zeros(self.const_off.size,
                                                                      np.int64)])
        start = int(self.const_off[self.count])
        self.const_buf[start:end] = np.frombuffer(tok, dtype=np.uint8)
        self.const_off[self.count + 1] = end
        j = int(np.searchsorted(self.keys, bits))
        self.keys = np.insert(self.keys, j, bits)
        self.slots = np.insert(self.slots, j, self.count)
        self.count += 1

    def text(self, op: np.ndarray, arity: np.ndarray, value: np.ndarray) -> str:
        """The text of one program: :meth:`texts` of one (one printing kernel to compile,
        not two)."""
        return self.texts(op, arity, value, np.array([0, op.shape[0]], dtype=np.int64))[0]

    def texts(self, op: np.ndarray, arity: np.ndarray, value: np.ndarray,
              off: np.ndarray) -> list[str]:
        """The texts of many programs (program ``p``: nodes ``off[p]:off[p + 1]``) in one
        compiled call (more when new constants turn up)."""
        n = off.shape[0] - 1
        lens = np.diff(off)
        out = np.zeros(int((27 * lens + 8).sum()) + 8, dtype=np.uint8)
        out_off = np.zeros(n + 1, dtype=np.int64)
        # the printing kernels are compiled for read-only inputs only
        op, arity, value, off = (readonly(a) for a in (op, arity, value, off))
        bits = value.view(np.int64)
        start = 0
        while True:
            p, i = kernels.print_many(op, arity, bits, off, self.name_buf, self.name_off,
                                      self.keys, self.slots, self.const_buf, self.const_off, out,
                                      out_off, start)
            if p == n:
                break
            j = int(off[p]) + int(i)
            self.add(int(bits[j]), float(value[j]))
            start = int(p)
        whole = out[: out_off[n]].tobytes().decode("ascii")
        b = out_off.tolist()
        return [whole[b[k]:b[k + 1]] for k in range(n)]


_PRINTER: Printer | None = None


def print_text(op: np.ndarray, arity: np.ndarray, value: np.ndarray) -> str:
    """The Lisp text of well-formed prefix arrays (the compiled printer; equal to
    :func:`print_python`, tested)."""
    global _PRINTER
    if _PRINTER is None:
        _PRINTER = Printer()
    return _PRINTER.text(op, arity, value)


def print_texts(op: np.ndarray, arity: np.ndarray, value: np.ndarray,
                off: np.ndarray) -> list[str]:
    """:func:`print_text` of each of many programs stored back to back (program ``p``:
    nodes ``off[p]:off[p + 1]`` of the three arrays), in one compiled call."""
    global _PRINTER
    if _PRINTER is None:
        _PRINTER = Printer()
    return _PRINTER.texts(op, arity, value, off)


def packed_arrays(programs) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``(op, arity, value, offsets)`` of ``programs`` stored back to back (program ``p``:
    nodes ``offsets[p]:offsets[p + 1]``), the form the many-program kernels take."""
    off = np.zeros(len(programs) + 1, dtype=np.int64)
    np.cumsum([p.op.shape[0] for p in programs], out=off[1:])
    return (np.concatenate([p.op for p in programs]),
            np.concatenate([p.arity for p in programs]),
            np.concatenate([p.value for p in programs]), off)


def prepare_code(programs) -> None:
    """Give every program without its engine bytecode yet (:attr:`Program.run_code`, and
    its subtree sizes) both, computed in one compiled call (``kernels.bytecode_many``: the
    same arrays as computing them one program at a time)."""
    todo = [p for p in programs if "run_code" not in p.__dict__]
    if not todo:
        return
    op, arity, value, off = packed_arrays(todo)
    size, cop, cia, cfa, code_off = kernels.bytecode_many(kernels.CODE.address(), op, arity,
                                                          value, off)
    for a in (size, cop, cia, cfa):
        a.setflags(write=False)
    b, c = off.tolist(), code_off.tolist()
    for k, p in enumerate(todo):
        d = p.__dict__
        if "size" not in d:
            d["size"] = size[b[k]:b[k + 1]]
        d["run_code"] = (cop[c[k]:c[k + 1]], cia[c[k]:c[k + 1]], cfa[c[k]:c[k + 1]])


def parse(text: str) -> Program:
    """Parse the Lisp form of a program.

    ``;`` starts a comment that runs to the end of the line (champion files open with
    ``;;`` lines); positions in error messages count in the text as given, comments included.
    Raises :class:`ProgramSyntaxError` (a ``ValueError``) naming the token and its position
    for malformed text, unknown functions, wrong arity and empty input.
    """
    if not isinstance(text, str):
        raise ProgramSyntaxError(f"a program is text, not {type(text).__name__}")
    ops: list[int] = []
    arity: list[int] = []
    value: list[float] = []
    # Stack of open lists: (index of the function node, position of its '(')
    open_: list[tuple[int, int]] = []
    done = False
    pending_fn = False  # just read '(' and expect a function name
    paren_pos = 0
    for m in _TOKEN.finditer(text):
        tok, pos = m.group(), m.start()
        if tok[0] == ";":  # a comment, to the end of the line
            continue
        if done:
            raise ProgramSyntaxError("unexpected token after the end of the program", tok, pos,
                                     text)
        if pending_fn:
            if tok in ("(", ")"):
                msg = "empty list" if tok == ")" else "a function name is expected, not"
                raise ProgramSyntaxError(msg, tok if tok == "(" else "()",
                                         pos if tok == "(" else paren_pos, text)
            name = tok.lower()
            if name not in oc.BY_NAME:
                if _LITERAL.match(tok):
                    raise ProgramSyntaxError("a number cannot be called as a function", tok,
                                             pos, text)
                raise ProgramSyntaxError("unknown function", tok, pos, text)
            ops.append(oc.BY_NAME[name])
            arity.append(0)
            value.append(0.0)
            open_.append((len(ops) - 1, pos))
            pending_fn = False
            continue
        if tok == "(":
            if open_:
                arity[open_[-1][0]] += 1
            pending_fn, paren_pos = True, pos
        elif tok == ")":
            if not open_:
                raise ProgramSyntaxError("unbalanced closing parenthesis", tok, pos, text)
            idx, fpos = open_.pop()
            msg = oc.check_arity(ops[idx], arity[idx])
            if msg:
                raise ProgramSyntaxError(msg + ":", oc.NAMES[ops[idx]], fpos, text)
            done = not open_
        else:
            if not _LITERAL.match(tok):
                if tok.lower() in oc.BY_NAME:
                    raise ProgramSyntaxError("function used without parentheses", tok, pos, text)
                raise ProgramSyntaxError("not a number or a known function:", tok, pos, text)
            v = float(tok)
            if not math.isfinite(v):
                raise ProgramSyntaxError("literal is not a finite double:", tok, pos, text)
            if open_:
                arity[open_[-1][0]] += 1
            ops.append(oc.CONST)
            arity.append(0)
            value.append(v)
            done = not open_
    if pending_fn:
        raise ProgramSyntaxError("input ends after an opening parenthesis", "(", paren_pos, text)
    if open_:
        idx, fpos = open_[-1]
        raise ProgramSyntaxError("missing closing parenthesis for", oc.NAMES[ops[idx]], fpos,
                                 text)
    if not ops:
        raise ProgramSyntaxError("empty program: no expression in the input")
    return Program(ops, arity, value)
