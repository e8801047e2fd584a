"""Peer tools (optional extras): independent checks by the tools a user would pick."""
