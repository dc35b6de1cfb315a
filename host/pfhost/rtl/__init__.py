"""The RTL from the host: the simulator runner, the sim-server, the rtl backend, synthesis."""
