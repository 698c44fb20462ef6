"""Frames, figures, reports and views built from soccerlog logs."""
