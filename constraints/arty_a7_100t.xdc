## Digilent Arty A7-100T (xc7a100tcsg324-1), for rtl/boards/arty_a7_100t_top.v.
## Pins and names as in Digilent's Arty-A7-100-Master.xdc.

## 100 MHz clock
set_property -dict { PACKAGE_PIN E3  IOSTANDARD LVCMOS33 } [get_ports { CLK100MHZ }];
create_clock -add -name sys_clk_pin -period 10.00 -waveform {0 5} [get_ports { CLK100MHZ }];

## Reset button (ck_rst, active low)
set_property -dict { PACKAGE_PIN C2  IOSTANDARD LVCMOS33 } [get_ports { ck_rst }];

## USB-UART
set_property -dict { PACKAGE_PIN A9  IOSTANDARD LVCMOS33 } [get_ports { uart_txd_in }];
set_property -dict { PACKAGE_PIN D10 IOSTANDARD LVCMOS33 } [get_ports { uart_rxd_out }];

## LEDs LD4..LD7: max sector (3 bits), heartbeat
set_property -dict { PACKAGE_PIN H5  IOSTANDARD LVCMOS33 } [get_ports { led[0] }];
set_property -dict { PACKAGE_PIN J5  IOSTANDARD LVCMOS33 } [get_ports { led[1] }];
set_property -dict { PACKAGE_PIN T9  IOSTANDARD LVCMOS33 } [get_ports { led[2] }];
set_property -dict { PACKAGE_PIN T10 IOSTANDARD LVCMOS33 } [get_ports { led[3] }];

## Asynchronous inputs and slow outputs: the UART RX and the button pass
## two-flop synchronisers in the design (uart_rx, pf_reset_sync); the UART TX
## and the LEDs are far slower than the clock.  No timing relation to check.
set_input_delay -clock sys_clk_pin 0.000 [get_ports { uart_txd_in ck_rst }];
set_false_path -from [get_ports { uart_txd_in ck_rst }];
set_false_path -to [get_ports { uart_rxd_out led[*] }];

set_property CFGBVS VCCO [current_design];
set_property CONFIG_VOLTAGE 3.3 [current_design];
