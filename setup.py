"""The one thing pyproject.toml cannot state: the parts library and the bundled assemblies live at
the top of the repository (library/, assemblies/, sweeps/) and ship inside the package as
gearnet.library, gearnet.assemblies and gearnet.sweeps (gearnet/assembly/bundled.py finds them, installed or editable)."""
from setuptools import find_packages, setup

DATA = {"gearnet.library": "library", "gearnet.assemblies": "assemblies", "gearnet.sweeps": "sweeps"}

setup(packages=find_packages(include=["gearnet", "gearnet.*"]) + list(DATA),
      package_dir=DATA,
      package_data={name: ["*.yaml", "*.csv"] for name in DATA})
