"""The one thing pyproject.toml cannot state: the parts library and the bundled assemblies live at
the top of the repository (library/, assemblies/) and ship inside the package as gearnet.library
and gearnet.assemblies (gearnet/assembly/bundled.py finds them, installed or editable)."""
from setuptools import find_packages, setup

DATA = {"gearnet.library": "library", "gearnet.assemblies": "assemblies"}

setup(packages=find_packages(include=["gearnet", "gearnet.*"]) + list(DATA),
      package_dir=DATA,
      package_data={name: ["*.yaml", "*.csv"] for name in DATA})
