"""`python -m gearnet.cli ...`"""
import sys

from . import main

sys.exit(main())
