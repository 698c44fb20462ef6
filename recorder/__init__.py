"""The MCAP log layer of soccerlog. Knows nothing of the simulator."""
