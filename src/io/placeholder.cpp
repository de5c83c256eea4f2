namespace sloshsph { int io_placeholder = 0; }
