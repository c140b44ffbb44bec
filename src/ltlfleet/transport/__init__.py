"""How agents and the simulator talk.

The Bus protocol and its implementations (in-process, ticked, Zenoh), the codec, the
wire format of the simulator protocol, topic names and injected faults.
"""
