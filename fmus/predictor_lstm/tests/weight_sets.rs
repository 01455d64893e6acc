//! Each shipped weight set is chosen by the input chain the contract declares, and a chain the
//! sets were not fitted for is refused at initialization, naming the parameter.

predictor_common::weight_set_selection_tests!(predictor_lstm::Lstm, predictor_lstm::WEIGHTS_STEM);
