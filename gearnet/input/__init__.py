"""The input boundary: units, located YAML, parameter schemas, series files."""
