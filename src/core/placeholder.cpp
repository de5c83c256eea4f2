// placeholder so the library has a source until the solver lands
namespace sloshsph { int placeholder_symbol = 0; }
