"""Pure physics formulas: gear geometry, Hertz rolling contact, wind and aerodynamics, frames."""
