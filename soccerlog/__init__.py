"""soccerlog: record, replay, rescore and analyse simulated SoccerBots robot-soccer games."""

__version__ = "0.1.0"
