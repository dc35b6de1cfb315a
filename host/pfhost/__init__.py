"""pfhost: golden model, world, protocol and host tools of the FPGA particle-filter bench."""
__version__ = "0.1.0"
