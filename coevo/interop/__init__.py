"""Bridges to other tools: :mod:`coevo.interop.deap` (DEAP's GP trees and algorithms).

Each bridge is an optional extra, imported only when asked for."""
