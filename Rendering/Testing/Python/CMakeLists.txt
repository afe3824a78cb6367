# Python tests of the rendering module are added here as the mapper lands.
