## Digilent Nexys Video (xc7a200tsbg484-1), for rtl/boards/nexys_video_top.v.
## Pins and names as in Digilent's Nexys-Video-Master.xdc.

## 100 MHz clock
set_property -dict { PACKAGE_PIN R4  IOSTANDARD LVCMOS33 } [get_ports { sysclk }];
create_clock -add -name sys_clk_pin -period 10.00 -waveform {0 5} [get_ports { sysclk }];

## CPU reset button (cpu_resetn, active low, bank 35 at 1.5 V)
set_property -dict { PACKAGE_PIN G4  IOSTANDARD LVCMOS15 } [get_ports { cpu_resetn }];

## USB-UART
set_property -dict { PACKAGE_PIN V18 IOSTANDARD LVCMOS33 } [get_ports { uart_tx_in }];
set_property -dict { PACKAGE_PIN AA19 IOSTANDARD LVCMOS33 } [get_ports { uart_rx_out }];

## LEDs LD0..LD7 (bank 13 at 2.5 V): max sector (3 bits), started, heartbeat on LD7
set_property -dict { PACKAGE_PIN T14 IOSTANDARD LVCMOS25 } [get_ports { led[0] }];
set_property -dict { PACKAGE_PIN T15 IOSTANDARD LVCMOS25 } [get_ports { led[1] }];
set_property -dict { PACKAGE_PIN T16 IOSTANDARD LVCMOS25 } [get_ports { led[2] }];
set_property -dict { PACKAGE_PIN U16 IOSTANDARD LVCMOS25 } [get_ports { led[3] }];
set_property -dict { PACKAGE_PIN V15 IOSTANDARD LVCMOS25 } [get_ports { led[4] }];
set_property -dict { PACKAGE_PIN W16 IOSTANDARD LVCMOS25 } [get_ports { led[5] }];
set_property -dict { PACKAGE_PIN W15 IOSTANDARD LVCMOS25 } [get_ports { led[6] }];
set_property -dict { PACKAGE_PIN Y13 IOSTANDARD LVCMOS25 } [get_ports { led[7] }];

## Asynchronous inputs and slow outputs: the UART RX and the button pass
## two-flop synchronisers in the design (uart_rx, pf_reset_sync); the UART TX
## and the LEDs are far slower than the clock.  No timing relation to check.
set_input_delay -clock sys_clk_pin 0.000 [get_ports { uart_tx_in cpu_resetn }];
set_false_path -from [get_ports { uart_tx_in cpu_resetn }];
set_false_path -to [get_ports { uart_rx_out led[*] }];

set_property CFGBVS VCCO [current_design];
set_property CONFIG_VOLTAGE 3.3 [current_design];
