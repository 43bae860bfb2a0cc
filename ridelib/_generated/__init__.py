"""Numeric code generated from :mod:`ridelib.symbolic`; see that package."""
