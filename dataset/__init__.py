"""dexgrasp_dataset"""
