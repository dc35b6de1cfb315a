"""The RTL simulated: cocotb's runner with builds cached per shape and simulator (runner), what differs between
Icarus and Verilator (simulators), top behind a socket (simserver), the design as a device and as a loop backend
(backend), the Arty netlist through its UART pins (gatesim), Verilator's run-time objects kept between builds
(verilated_cache)."""
