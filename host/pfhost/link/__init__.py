"""The serial link: the frame codec, the host's end (pyserial), the device's golden model, a fake device."""
