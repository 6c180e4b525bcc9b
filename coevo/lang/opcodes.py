"""Opcodes of the critter language and of the interpreter's bytecode.

Programs are stored in prefix order (``op``, ``arity``, ``value`` arrays); the interpreter
runs a postfix bytecode with jumps compiled from it, so that ``iflte`` stays lazy.
"""

from __future__ import annotations

# Tree (prefix) opcodes.
CONST = 0
ADD = 1
SUB = 2
MUL = 3
DIV = 4  # protected division, `%`
ABS = 5
IFLTE = 6
TURN = 7
LOOK = 8

NAMES: dict[int, str] = {
    ADD: "+",
    SUB: "-",
    MUL: "*",
    DIV: "%",
    ABS: "abs",
    IFLTE: "iflte",
    TURN: "turn",
    LOOK: "look-for-obstacle",
}
BY_NAME: dict[str, int] = {name: op for op, name in NAMES.items()}

#: Functions with a fixed number of arguments.
FIXED_ARITY: dict[int, int] = {DIV: 2, ABS: 1, IFLTE: 4, TURN: 1, LOOK: 1}
#: Variadic functions (as in Common Lisp) and their least number of arguments.
MIN_ARITY: dict[int, int] = {ADD: 0, SUB: 1, MUL: 0}

# Bytecode opcodes (ADD..LOOK keep their tree numbers).
PUSH = 0
JNLE = 9  # pop b, a; jump to target unless a <= b
JMP = 10

# Superinstructions: only in the engine's bytecode (``kernels.run_bytecode``), never in
# ``Program.code``. ``c`` is the instruction's constant (its ``farg``), ``t`` its target
# (``iarg``), ``top`` the value on top of the stack; each computes what the plain
# instructions it replaces compute, with the same operations in the same order.
LOOKC = 11  # push look(c)            (PUSH c; LOOK)
TURNC = 12  # push turn(c)            (PUSH c; TURN)
JNLEC = 13  # pop a; to t unless a <= c   (PUSH c; JNLE)
CJNLE = 14  # pop b; to t unless c <= b   (PUSH c before b's code; JNLE)
ADD2 = 15  # pop b; top = top + b    (ADD with 2 arguments)
SUB2 = 16  # pop b; top = top - b
MUL2 = 17  # pop b; top = top * b
ADDC = 18  # top = top + c           (PUSH c; ADD 2)
CADD = 19  # top = c + top           (PUSH c before the other argument's code; ADD 2)
SUBC = 20  # top = top - c
CSUB = 21  # top = c - top
MULC = 22  # top = top * c
CMUL = 23  # top = c * top
DIVC = 24  # top = 1.0 if c == 0.0 else top / c
CDIV = 25  # top = 1.0 if top == 0.0 else c / top
NEG = 26  # top = -top               (SUB with 1 argument)
PUSHJ = 27  # push c; to t            (PUSH c; JMP: a constant then-branch)
LOOKCJ = 28  # pop nothing; look(c) to t unless look(c) <= c2 (LOOKC c; JNLEC c2), c2 the
#             next slot's farg (that slot is never run)
#: Opcodes of the plain bytecode (``Program.code``): what ``brute=True`` runs.
PLAIN = (PUSH, ADD, SUB, MUL, DIV, ABS, TURN, LOOK, JNLE, JMP)

#: The paper's terminal set, the constants of the random generator.
TERMINALS: tuple[float, ...] = (0.0, 0.01, 0.1, 0.5, 2.0)
#: The paper's function set.
FUNCTIONS: tuple[int, ...] = (ADD, SUB, MUL, DIV, ABS, IFLTE, TURN, LOOK)


def check_arity(op: int, n: int) -> str | None:
    """Say what is wrong with giving ``n`` arguments to ``op``, or None if nothing is."""
    if op in FIXED_ARITY:
        want = FIXED_ARITY[op]
        if n != want:
            plural = "s" if want != 1 else ""
            return f"{NAMES[op]} takes {want} argument{plural}, got {n}"
    elif op in MIN_ARITY and n < MIN_ARITY[op]:
        return f"{NAMES[op]} takes at least {MIN_ARITY[op]} argument, got {n}"
    return None
