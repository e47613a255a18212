"""Simulated worlds: `worlds.household` (symbolic scene graph) and `worlds.tabletop` (2D pymunk tabletop).

Worlds import neither `reference` nor `llm_stub`.
"""
