"""The GP language of the critters: flat prefix programs, parse/print, generation."""

from coevo.lang.program import Program, ProgramError, ProgramSyntaxError, parse

__all__ = ["Program", "ProgramError", "ProgramSyntaxError", "parse"]
