"""python -m kinlog.datalog.checker BUNDLE [--rules DIR] [--quiet]"""
import sys

from .cli import main

sys.exit(main())
