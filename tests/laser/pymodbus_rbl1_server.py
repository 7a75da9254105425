#!/usr/bin/python3
"""A third-party RBL-1 server (pymodbus 3.0, Debian python3-pymodbus) for interop tests.

Same register map as docs/protocols.md, "The RBL-1 register map", with just enough behaviour for the driver:
EMISSION_ENABLE = 1 with a power set-point > 0 makes STATE EMITTING and ACTUAL_POWER follow,
0 makes it ARMED again. Listens on 127.0.0.1, port 0; prints the real port on stdout.
"""
import asyncio

from pymodbus.datastore import ModbusSequentialDataBlock, ModbusServerContext, ModbusSlaveContext
from pymodbus.server.async_io import ModbusTcpServer

ARMED, EMITTING = 1, 3
IR = [ARMED, 0, 0x000B, 0xFA68, 250, 250, 0b1001, 0, 0x0100, 1, 5000, 0x000B, 0xBFD0, 0x000C, 0x3500]
HR = [0, 0x000B, 0xFA68, 250, 2000, 0, 2000]


class Rbl1Context(ModbusSlaveContext):
    def setValues(self, fc_as_hex, address, values):
        super().setValues(fc_as_hex, address, values)
        if fc_as_hex in (5, 15) and address == 0:
            power = self.getValues(3, 0, 1)[0]
            on = bool(values[0]) and power > 0
            super().setValues(4, 0, [EMITTING if on else ARMED, power if on else 0])


async def main():
    slave = Rbl1Context(co=ModbusSequentialDataBlock(0, [False] * 3), hr=ModbusSequentialDataBlock(0, HR),
                        ir=ModbusSequentialDataBlock(0, IR), di=ModbusSequentialDataBlock(0, [False]), zero_mode=True)
    server = ModbusTcpServer(ModbusServerContext(slaves=slave, single=True), address=("127.0.0.1", 0))
    task = asyncio.create_task(server.serve_forever())
    await server.serving
    print(f"port {server.server.sockets[0].getsockname()[1]}", flush=True)
    await task


if __name__ == "__main__":
    asyncio.run(main())
