#!/usr/bin/env python3
"""`make synth`: yosys resource estimates of pf_bank per K, written to docs/resources.md (pfhost.flows.reports)."""
import sys

from pfhost.flows.reports import main

if __name__ == "__main__":
    sys.exit(main())
