"""Ride on a random track: track spectra and profiles, random response, time domain, comfort.

* :mod:`~antibend.ride.track` — ORE B176 and FRA spectra, random profiles;
* :mod:`~antibend.ride.random_response` — response PSDs through the wheelsets' delays;
* :mod:`~antibend.ride.timedomain` — exact discretisation of the state space on a profile;
* :mod:`~antibend.ride.comfort` — frequency weightings and comfort indices.
"""
