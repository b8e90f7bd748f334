"""MJCF models of the kangaroo robot. Installed as the package data ``kangaroo_gym.envs_assets``."""
