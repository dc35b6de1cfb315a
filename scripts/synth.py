#!/usr/bin/env python3
"""`make synth`: yosys resource estimates of pf_bank per K, written to docs/resources.md (pfhost.rtl.synth)."""
import sys

from pfhost.rtl.synth import main

if __name__ == "__main__":
    sys.exit(main())
