namespace sloshsph { int tank_placeholder = 0; }
